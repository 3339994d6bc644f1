// The closed loop's driving between two control ticks (tools/sim/closed_loop.hpp): the body is
// checked at every integration step, not only where the control period ends.
#include "closed_loop.hpp"

#include <memory>

#include <gtest/gtest.h>

#include "rteb/core/collision.hpp"

namespace rteb::sim {
namespace {

// The default simulated Hunter 2.0 at `start`, commanded straight ahead at full speed.
std::unique_ptr<hal::SimulatedAckermannDrive> FullSpeedAhead(const Pose2& start) {
  auto drive = std::make_unique<hal::SimulatedAckermannDrive>(hal::SimulatedDriveOptions());
  drive->Reset(start);
  hal::DriveCommand full;
  full.speed_mps = drive->options().model.max_speed_mps;
  drive->SendCommand(full);
  return drive;
}

// Where that drive is after one control period of `dt_s`, on an empty map.
Pose2 EndOfPeriod(const Pose2& start, double dt_s) {
  const auto drive = FullSpeedAhead(start);
  EXPECT_TRUE(drive->Step(dt_s).ok());
  return drive->pose();
}

TEST(DriveControlPeriod, AThinObstacleCrossedWithinOnePeriodIsACollision) {
  const Footprint body = Footprint::Hunter2();
  const Pose2 start(2.0, 3.0, 0.0);
  constexpr double kPeriodS = 2.0;
  const Pose2 end = EndOfPeriod(start, kPeriodS);
  // A one-cell strip across the way, ahead of the body at the start and behind it at the end.
  const double free_from = start.x() + body.front_m, free_to = end.x() - body.rear_m;
  ASSERT_GT(free_to - free_from, 0.3) << "the period must carry the body clear past the strip";
  OccupancyGrid truth(200, 60, 0.1);
  const int strip = static_cast<int>((free_from + free_to) / 2.0 / 0.1);
  for (int y = 0; y < truth.height(); ++y) truth.Set(strip, y, CellState::kOccupied);
  // Checked only at the ticks, the period would look free.
  ASSERT_FALSE(FootprintCollides(truth, body, start));
  ASSERT_FALSE(FootprintCollides(truth, body, end));

  const auto drive = FullSpeedAhead(start);
  RunMetrics metrics;
  const PeriodMotion motion = DriveControlPeriod(*drive, 10.0, kPeriodS, truth, body, &metrics);
  EXPECT_TRUE(motion.collided);
  EXPECT_TRUE(FootprintCollides(truth, body, motion.pose)) << motion.pose;
  EXPECT_LT(motion.pose.x(), end.x());  // stopped at the strip, not at the period's end
  EXPECT_GT(metrics.time_s, 10.0);
  EXPECT_LT(metrics.time_s, 10.0 + kPeriodS);
  EXPECT_NEAR(metrics.distance_m, motion.pose.x() - start.x(), 1e-9);
}

TEST(DriveControlPeriod, AFreePeriodEndsWhereOneStepEndsAndAccountsForTheMotion) {
  const Footprint body = Footprint::Hunter2();
  const Pose2 start(2.0, 3.0, 0.0);
  const Pose2 end = EndOfPeriod(start, 1.0);
  const OccupancyGrid truth(200, 60, 0.1);
  const auto drive = FullSpeedAhead(start);
  RunMetrics metrics;
  const PeriodMotion motion = DriveControlPeriod(*drive, 0.0, 1.0, truth, body, &metrics);
  EXPECT_FALSE(motion.collided);
  EXPECT_NEAR(motion.pose.x(), end.x(), 1e-12);
  EXPECT_NEAR(motion.pose.y(), end.y(), 1e-12);
  EXPECT_DOUBLE_EQ(motion.speed_mps, drive->speed_mps());
  EXPECT_NEAR(metrics.time_s, 1.0, 1e-12);
  EXPECT_NEAR(metrics.distance_m, end.x() - start.x(), 1e-9);
  EXPECT_GT(metrics.control_effort, 0.0);
}

}  // namespace
}  // namespace rteb::sim
