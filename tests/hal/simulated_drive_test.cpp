#include "rteb/hal/simulated_drive.hpp"

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"

namespace rteb::hal {
namespace {

TEST(ClampCommand, AcceptsCommandsInsideTheLimits) {
  const AckermannModel m = AckermannModel::Hunter2();
  const CommandOutcome o = ClampCommand(m, {1.0, -0.2});
  EXPECT_EQ(o.status, CommandStatus::kAccepted);
  EXPECT_TRUE(o.accepted());
  EXPECT_FALSE(o.speed_clamped || o.steering_clamped);
  EXPECT_DOUBLE_EQ(o.applied.speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(o.applied.steering_rad, -0.2);
  EXPECT_TRUE(o.message.empty());
  EXPECT_EQ(ClampCommand(m, {m.max_speed_mps, m.max_steering_rad}).status, CommandStatus::kAccepted);
}

TEST(ClampCommand, ClampsAndSaysWhich) {
  const AckermannModel m = AckermannModel::Hunter2();  // 1.5 forward, 1.0 reverse, 0.37 rad
  CommandOutcome o = ClampCommand(m, {3.0, 0.1});
  EXPECT_EQ(o.status, CommandStatus::kClamped);
  EXPECT_TRUE(o.speed_clamped);
  EXPECT_FALSE(o.steering_clamped);
  EXPECT_DOUBLE_EQ(o.applied.speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(o.requested.speed_mps, 3.0);
  EXPECT_NE(o.message.find("speed_mps"), std::string::npos);
  o = ClampCommand(m, {-2.0, -1.0});
  EXPECT_TRUE(o.speed_clamped && o.steering_clamped);
  EXPECT_DOUBLE_EQ(o.applied.speed_mps, -1.0);
  EXPECT_DOUBLE_EQ(o.applied.steering_rad, -0.37);
  EXPECT_NE(o.message.find("steering_rad"), std::string::npos);
  AckermannModel forward_only = m;
  forward_only.max_reverse_speed_mps = 0.0;
  o = ClampCommand(forward_only, {-0.5, 0.0});
  EXPECT_TRUE(o.speed_clamped);
  EXPECT_DOUBLE_EQ(o.applied.speed_mps, 0.0);
}

TEST(ClampCommand, RejectsNonFiniteCommands) {
  const AckermannModel m = AckermannModel::Hunter2();
  for (const DriveCommand c : {DriveCommand{std::nan(""), 0.0}, DriveCommand{0.5, INFINITY}}) {
    const CommandOutcome o = ClampCommand(m, c);
    EXPECT_EQ(o.status, CommandStatus::kRejected);
    EXPECT_FALSE(o.accepted());
    EXPECT_EQ(o.applied.speed_mps, 0.0);
    EXPECT_FALSE(o.message.empty());
  }
  EXPECT_STREQ(ToString(CommandStatus::kClamped), "clamped");
}

TEST(SimulatedDrive, DefaultsAreValidAndBadOptionsThrow) {
  std::string why;
  EXPECT_TRUE(SimulatedDriveOptions().IsValid(&why)) << why;
  SimulatedDriveOptions bad;
  bad.speed_time_constant_s = -1.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("speed_time_constant_s"), std::string::npos);
  EXPECT_THROW(SimulatedAckermannDrive{bad}, std::invalid_argument);
  bad = SimulatedDriveOptions();
  bad.model.wheelbase_m = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("wheelbase_m"), std::string::npos);
  bad = SimulatedDriveOptions();
  bad.speed_measurement_noise_mps = -0.1;
  EXPECT_FALSE(bad.IsValid(&why));
  // A step so small that a long Step would need more integration steps than an int holds.
  bad = SimulatedDriveOptions();
  bad.max_integration_step_s = 1e-10;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("max_integration_step_s"), std::string::npos);
}

TEST(SimulatedDrive, AppliesTheClampedCommandAndStopsOnARejectedOne) {
  SimulatedAckermannDrive drive;
  CommandOutcome o = drive.SendCommand({5.0, 0.2});
  EXPECT_EQ(o.status, CommandStatus::kClamped);
  EXPECT_DOUBLE_EQ(drive.command().speed_mps, 1.5);
  ASSERT_TRUE(drive.Step(3.0).ok());
  EXPECT_NEAR(drive.speed_mps(), 1.5, 1e-3);
  EXPECT_LE(drive.speed_mps(), 1.5 + 1e-12);
  o = drive.SendCommand({std::nan(""), 0.0});
  EXPECT_EQ(o.status, CommandStatus::kRejected);
  EXPECT_DOUBLE_EQ(drive.command().speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(drive.command().steering_rad, 0.2);  // steering held
  EXPECT_DOUBLE_EQ(o.applied.speed_mps, 0.0);  // the report says what the drive follows
  EXPECT_DOUBLE_EQ(o.applied.steering_rad, 0.2);
  ASSERT_TRUE(drive.Step(5.0).ok());
  EXPECT_NEAR(drive.speed_mps(), 0.0, 1e-6);
}

TEST(SimulatedDrive, SteeringRateIsLimited) {
  SimulatedAckermannDrive drive;  // 1.0 rad/s
  drive.SendCommand({0.5, 0.37});
  double previous = drive.steering_rad();
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(drive.Step(0.01).ok());
    const double now = drive.steering_rad();
    EXPECT_LE(std::abs(now - previous), 1.0 * 0.01 + 1e-12);
    previous = now;
    if (i == 9) {
      EXPECT_NEAR(now, 0.1, 1e-12);  // 0.1 s at 1 rad/s
    }
  }
  EXPECT_NEAR(drive.steering_rad(), 0.37, 1e-12);
  // Full lock to full lock: 0.74 rad takes 0.74 s.
  drive.SendCommand({0.5, -0.37});
  ASSERT_TRUE(drive.Step(0.5).ok());
  EXPECT_NEAR(drive.steering_rad(), 0.37 - 0.5, 1e-9);
  ASSERT_TRUE(drive.Step(0.3).ok());
  EXPECT_NEAR(drive.steering_rad(), -0.37, 1e-12);
}

TEST(SimulatedDrive, SpeedFollowsAFirstOrderLag) {
  SimulatedDriveOptions o;
  o.speed_time_constant_s = 0.4;
  o.model.max_accel_mps2 = 100.0;  // lag only
  SimulatedAckermannDrive drive(o);
  drive.SendCommand({1.0, 0.0});
  ASSERT_TRUE(drive.Step(0.4).ok());
  EXPECT_NEAR(drive.speed_mps(), 1.0 - std::exp(-1.0), 1e-9);
  ASSERT_TRUE(drive.Step(0.8).ok());
  EXPECT_NEAR(drive.speed_mps(), 1.0 - std::exp(-3.0), 1e-9);
}

TEST(SimulatedDrive, AccelerationIsLimited) {
  SimulatedDriveOptions o;
  o.speed_time_constant_s = 0.0;
  o.model.max_accel_mps2 = 0.5;
  SimulatedAckermannDrive drive(o);
  drive.SendCommand({1.5, 0.0});
  ASSERT_TRUE(drive.Step(1.0).ok());
  EXPECT_NEAR(drive.speed_mps(), 0.5, 1e-9);
  // Distance under constant acceleration: a t^2 / 2.
  EXPECT_NEAR(drive.pose().x(), 0.25, 1e-3);
  EXPECT_NEAR(drive.pose().y(), 0.0, 1e-12);
}

TEST(SimulatedDrive, ConstantCommandTracesTheTurningRadius) {
  for (const double steering : {0.05, 0.2, 0.37, -0.3}) {
    for (const double speed : {0.8, -0.6}) {
      SimulatedAckermannDrive drive;
      drive.SendCommand({speed, steering});
      ASSERT_TRUE(drive.Step(3.0).ok());  // let steering and speed settle
      const double expected = drive.model().wheelbase_m / std::tan(std::abs(steering));
      // Sample a full circle.
      const double period = 2.0 * kPi * expected / std::abs(speed);
      std::vector<Eigen::Vector2d> points;
      for (int i = 0; i < 60; ++i) {
        ASSERT_TRUE(drive.Step(period / 60.0).ok());
        points.push_back(drive.pose().position());
      }
      // Circumcentre of three points a third of a circle apart, then every point's radius.
      const Eigen::Vector2d a = points[0], b = points[20], c = points[40];
      const double d = 2.0 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
      const Eigen::Vector2d centre((a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) +
                                    c.squaredNorm() * (a.y() - b.y())) / d,
                                   (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) +
                                    c.squaredNorm() * (b.x() - a.x())) / d);
      for (const auto& p : points) {
        EXPECT_NEAR((p - centre).norm(), expected, 0.01 * expected) << "steering " << steering << " speed " << speed;
      }
      // The centre lies on the side the wheels point to (left for positive steering), relative to
      // the heading: (centre - pose) . left-normal has the sign of the steering.
      const Pose2 pose = drive.pose();
      const Eigen::Vector2d left(-std::sin(pose.theta()), std::cos(pose.theta()));
      EXPECT_GT((centre - pose.position()).dot(left) * steering, 0.0);
    }
  }
}

TEST(SimulatedDrive, StraightLineAndLongStepsAreSubdivided) {
  SimulatedAckermannDrive a, b;
  a.SendCommand({1.0, 0.1});
  b.SendCommand({1.0, 0.1});
  ASSERT_TRUE(a.Step(2.0).ok());
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(b.Step(0.005).ok());
  EXPECT_NEAR(a.pose().x(), b.pose().x(), 1e-9);
  EXPECT_NEAR(a.pose().y(), b.pose().y(), 1e-9);
  EXPECT_NEAR(a.time_s(), 2.0, 1e-12);
  EXPECT_GT(a.odometer_m(), 1.0);
  EXPECT_FALSE(a.Step(-0.1).ok());
  EXPECT_FALSE(a.Step(std::nan("")).ok());
  EXPECT_FALSE(a.Step(100.0).ok());
  EXPECT_NEAR(a.time_s(), 2.0, 1e-12);  // unchanged by the failures
}

TEST(SimulatedDrive, StopHoldsSteeringAndBringsSpeedToZero) {
  SimulatedAckermannDrive drive;
  drive.SendCommand({1.0, 0.3});
  ASSERT_TRUE(drive.Step(2.0).ok());
  ASSERT_TRUE(drive.Stop().ok());
  ASSERT_TRUE(drive.Step(3.0).ok());
  EXPECT_NEAR(drive.speed_mps(), 0.0, 1e-4);
  EXPECT_NEAR(drive.steering_rad(), 0.3, 1e-12);
  const auto m = drive.ReadMeasurement();
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m.value().steering_rad, 0.3);
  EXPECT_NEAR(m.value().stamp_s, 5.0, 1e-12);
}

TEST(SimulatedDrive, CommandWatchdogStopsTheVehicle) {
  SimulatedDriveOptions o;
  o.command_timeout_s = 0.5;
  SimulatedAckermannDrive drive(o);
  drive.SendCommand({1.0, 0.0});
  ASSERT_TRUE(drive.Step(0.4).ok());
  EXPECT_DOUBLE_EQ(drive.command().speed_mps, 1.0);
  ASSERT_TRUE(drive.Step(0.2).ok());
  EXPECT_DOUBLE_EQ(drive.command().speed_mps, 0.0);
  drive.SendCommand({1.0, 0.0});
  EXPECT_DOUBLE_EQ(drive.command().speed_mps, 1.0);
}

TEST(SimulatedDrive, SeededNoiseIsDeterministicAndHasTheConfiguredSpread) {
  SimulatedDriveOptions o;
  o.speed_process_noise_mps = 0.05;
  o.steering_process_noise_rad = 0.005;
  o.speed_measurement_noise_mps = 0.02;
  o.seed = 42;
  SimulatedAckermannDrive a(o), b(o);
  o.seed = 43;
  SimulatedAckermannDrive c(o);
  for (auto* d : {&a, &b, &c}) {
    d->SendCommand({1.0, 0.2});
    ASSERT_TRUE(d->Step(5.0).ok());
  }
  EXPECT_EQ(a.pose(), b.pose());
  EXPECT_NE(a.pose(), c.pose());
  double sum = 0.0, sum2 = 0.0;
  const int n = 4000;
  const double truth = a.speed_mps();
  for (int i = 0; i < n; ++i) {
    const double e = a.ReadMeasurement().value().speed_mps - truth;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(stddev, 0.02, 0.002);
  a.Reset();
  EXPECT_EQ(a.pose(), Pose2());
  EXPECT_EQ(a.time_s(), 0.0);
}

TEST(SimulatedDrive, SafeToUseFromSeveralThreads) {
  SimulatedAckermannDrive drive;
  std::atomic<bool> done{false};
  std::thread commander([&] {
    for (int i = 0; i < 2000; ++i) drive.SendCommand({(i % 3) * 0.5, (i % 5) * 0.1 - 0.2});
  });
  std::thread watchdog([&] {
    while (!done) {
      drive.Stop();
      (void)drive.ReadMeasurement();
    }
  });
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(drive.Step(0.001).ok());
  commander.join();
  done = true;
  watchdog.join();
  EXPECT_TRUE(drive.pose().IsFinite());
  EXPECT_NEAR(drive.time_s(), 2.0, 1e-9);
  EXPECT_LE(std::abs(drive.steering_rad()), drive.model().max_steering_rad + 1e-12);
}

}  // namespace
}  // namespace rteb::hal
