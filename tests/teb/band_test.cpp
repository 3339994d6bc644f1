// The band itself: initialisation, auto-resize, pruning, derived quantities; the feasibility
// check and the command extraction.
#include "rteb/teb/timed_elastic_band.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/teb/command.hpp"
#include "rteb/teb/feasibility.hpp"
#include "teb_scenarios.hpp"

namespace rteb {
namespace {

TEST(TimedElasticBand, StraightLineIsEvenAndForward) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0.3), Pose2(6, 0, -0.2), o);
  const double step = o.dt_ref_s * o.model.max_speed_mps;
  EXPECT_EQ(band.SegmentCount(), static_cast<int>(std::ceil(6.0 / step)));
  EXPECT_EQ(band.start(), Pose2(0, 0, 0.3));
  EXPECT_EQ(band.goal(), Pose2(6, 0, -0.2));
  for (int i = 1; i + 1 < band.PoseCount(); ++i) EXPECT_DOUBLE_EQ(band.pose(i).theta(), 0.0);
  for (int i = 0; i < band.SegmentCount(); ++i) {
    EXPECT_NEAR(band.SegmentLength(i), 6.0 / band.SegmentCount(), 1e-12);
    EXPECT_GE(band.dt(i), band.SegmentLength(i) / o.model.max_speed_mps - 1e-12);
    EXPECT_GT(band.SegmentSpeed(i), 0.0);
  }
}

TEST(TimedElasticBand, GoalBehindInitialisesBackwardsOnlyWhenAllowed) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(-3, 0, 0), o);
  for (int i = 0; i < band.SegmentCount(); ++i) EXPECT_LT(band.SegmentSpeed(i), 0.0);
  o.model.max_reverse_speed_mps = 0.0;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(-3, 0, 0), o);
  EXPECT_NEAR(std::abs(band.pose(1).theta()), kPi, 1e-12);  // forward-oriented, as TEB does
}

TEST(TimedElasticBand, MinSamplesAndShortBands) {
  TebOptions o;
  o.min_samples = 7;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(0.2, 0, 0), o);
  EXPECT_EQ(band.PoseCount(), 7);
  // Only a rotation: headings interpolated, finite intervals.
  band.InitStraightLine(Pose2(1, 1, 0), Pose2(1, 1, 1.2), o);
  EXPECT_EQ(band.PoseCount(), 7);
  EXPECT_TRUE(band.IsFinite());
  EXPECT_NEAR(band.pose(3).theta(), 0.6, 1e-12);
}

TEST(TimedElasticBand, SplitsForMinSamplesKeepToMinDt) {
  // A 1 mm path split into min_samples: halving the intervals must not go below min_dt_s.
  TebOptions o;
  TimedElasticBand band;
  Path path;
  path.poses = {PathPose{Pose2(0, 0, 0), Direction::kForward}, PathPose{Pose2(0.001, 0, 0), Direction::kForward}};
  ASSERT_TRUE(band.InitFromPath(Pose2(0, 0, 0), Pose2(0.001, 0, 0), path, o).ok());
  ASSERT_GE(band.PoseCount(), 3);
  for (int i = 0; i < band.SegmentCount(); ++i) EXPECT_GE(band.dt(i), o.min_dt_s) << i;
}

TEST(TimedElasticBand, AutoResizeSplitsAndMergesTowardsDtRef) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(10, 0, 0), o);
  // Slow the band down: every interval is 3x dt_ref, so every one is split.
  for (int i = 0; i < band.SegmentCount(); ++i) band.set_dt(i, 0.9);
  const double total = band.TotalTime();
  EXPECT_GT(band.AutoResize(o.dt_ref_s, o.dt_hysteresis_s, o.min_samples, o.max_samples), 0);
  EXPECT_NEAR(band.TotalTime(), total, 1e-9);  // resizing keeps the timing
  for (int i = 0; i < band.SegmentCount(); ++i) {
    EXPECT_LE(band.dt(i), o.dt_ref_s + o.dt_hysteresis_s + 1e-12);
    EXPECT_GE(band.dt(i), o.dt_ref_s - o.dt_hysteresis_s - 1e-12);
  }
  // Fast band: intervals of 0.05 s are merged, but never below min_samples poses.
  for (int i = 0; i < band.SegmentCount(); ++i) band.set_dt(i, 0.05);
  band.AutoResize(o.dt_ref_s, o.dt_hysteresis_s, o.min_samples, o.max_samples);
  for (int i = 0; i < band.SegmentCount(); ++i) EXPECT_GE(band.dt(i), o.dt_ref_s - o.dt_hysteresis_s - 1e-12);
  EXPECT_EQ(band.start(), Pose2(0, 0, 0));
  EXPECT_EQ(band.goal(), Pose2(10, 0, 0));
  // max_samples caps the splits.
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(1, 0, 0), o);
  ASSERT_LT(band.PoseCount(), 12);
  for (int i = 0; i < band.SegmentCount(); ++i) band.set_dt(i, 5.0);
  band.AutoResize(o.dt_ref_s, o.dt_hysteresis_s, 3, 12);
  EXPECT_EQ(band.PoseCount(), 12);
}

// With a hysteresis below dt_ref / 3 an interval can be too long whole and too short halved:
// the resize must end (it used to split and merge such an interval for ever).
TEST(TimedElasticBand, AutoResizeEndsForEveryHysteresis) {
  TebOptions o;
  TimedElasticBand band;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dt(0.01, 1.5), frac(0.0, 0.99);
  for (int trial = 0; trial < 200; ++trial) {
    band.InitStraightLine(Pose2(0, 0, 0), Pose2(6, 0, 0), o);
    for (int i = 0; i < band.SegmentCount(); ++i) band.set_dt(i, trial == 0 ? 0.45 : dt(rng));
    const double ref = trial == 0 ? 0.3 : 0.1 + dt(rng) / 3.0, h = trial == 0 ? 0.05 : frac(rng) * ref;
    const double total = band.TotalTime();
    const int changes = band.AutoResize(ref, h, 3, 500);
    EXPECT_LE(changes, 100 * 500);  // bounded, and above all it returned
    EXPECT_NEAR(band.TotalTime(), total, 1e-9);
    EXPECT_LE(band.PoseCount(), 500);
    // Every interval it left too long would have been too short halved.
    for (int i = 0; i < band.SegmentCount(); ++i)
      if (band.dt(i) > ref + h) {
        EXPECT_LT(0.5 * band.dt(i), ref - h) << "trial " << trial;
      }
  }
}

TEST(TimedElasticBand, InitialisationsKeepToMaxSamples) {
  TebOptions o;
  o.max_samples = 20;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(15, 0, 0), o);  // 34 poses at dt_ref * v_max
  EXPECT_EQ(band.PoseCount(), 20);
  EXPECT_EQ(band.goal(), Pose2(15, 0, 0));
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(1e12, 0, 0), o);  // no int overflow either
  EXPECT_EQ(band.PoseCount(), 20);
  // A path of 40 m with one cusp: thinned further, the cusp kept.
  Path path;
  for (int k = 0; k <= 300; ++k) path.poses.push_back({Pose2(0.1 * k, 0, 0), Direction::kForward});
  for (int k = 1; k <= 100; ++k) path.poses.push_back({Pose2(30.0 - 0.1 * k, 0, 0), Direction::kReverse});
  ASSERT_EQ(path.Cusps().size(), 1u);
  ASSERT_TRUE(band.InitFromPath(path.poses.front().pose, path.poses.back().pose, path, o).ok());
  EXPECT_LE(band.PoseCount(), 20);
  const Eigen::Vector2d cusp = path.poses[path.Cusps().front()].pose.position();
  bool has_cusp = false;
  for (int i = 0; i < band.PoseCount(); ++i) has_cusp = has_cusp || band.pose(i).position() == cusp;
  EXPECT_TRUE(has_cusp);
  // More cusps than poses allowed: refused, the band unchanged.
  Path zigzag;
  for (int k = 0; k < 30; ++k)
    zigzag.poses.push_back({Pose2(0.1 * (k % 2), 0.01 * k, 0), k % 2 ? Direction::kReverse : Direction::kForward});
  const int before = band.PoseCount();
  ASSERT_GT(zigzag.Cusps().size(), 18u);
  EXPECT_FALSE(band.InitFromPath(zigzag.poses.front().pose, zigzag.poses.back().pose, zigzag, o).ok());
  EXPECT_EQ(band.PoseCount(), before);
}

TEST(TimedElasticBand, PruneDropsPassedPoses) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(9, 0, 0), o);
  const int n = band.PoseCount();
  const Pose2 third = band.pose(3);
  const Pose2 robot(third.x() + 0.05, 0.02, 0.01);
  EXPECT_EQ(band.PruneAndReanchor(robot, 10, 3), 3);
  EXPECT_EQ(band.PoseCount(), n - 3);
  EXPECT_EQ(band.start(), robot);
  EXPECT_EQ(band.goal(), Pose2(9, 0, 0));
  // Never below min_samples.
  double off = -1.0;
  EXPECT_EQ(band.PruneAndReanchor(Pose2(8.9, 0, 0), 100, band.PoseCount(), &off), 0);
  EXPECT_NEAR(off, Distance(Pose2(8.9, 0, 0), robot), 1e-12);  // from the pose it replaced
}

TEST(TimedElasticBand, TurningRadiusOfAnArc) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(1, 0, 0), o);
  const double r = 2.5, a = 0.3;
  band.set_pose(1, Pose2(r * std::sin(a), r * (1 - std::cos(a)), a));
  EXPECT_NEAR(band.SegmentTurningRadius(0), r, 1e-12);
  EXPECT_TRUE(std::isinf(band.SegmentTurningRadius(band.SegmentCount() - 1)) ||
              band.SegmentTurningRadius(band.SegmentCount() - 1) > 0.0);
  const Trajectory traj = band.ToTrajectory();
  ASSERT_EQ(traj.size(), static_cast<std::size_t>(band.PoseCount()));
  EXPECT_NEAR(traj.Duration(), band.TotalTime(), 1e-12);
  EXPECT_NEAR(traj.points[0].v_mps, band.SegmentSpeed(0), 1e-12);
}

TEST(TimedElasticBand, LimitSegmentSpeedsSlowsOnlyTooFastSegmentsAndKeepsThePoses) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(4, 0, 0), o);
  ASSERT_GE(band.SegmentCount(), 4);
  // Segment 1 reverses; segments 0 and 1 are too fast, the others are slow enough.
  band.set_pose(2, Pose2(band.pose(0).x() - 0.5, 0.0, 0.0));
  band.set_pose(1, Pose2(band.pose(0).x() + 0.6, 0.0, 0.0));
  band.set_dt(0, 0.2);  // 3.0 m/s forwards
  band.set_dt(1, 0.4);  // 2.75 m/s backwards
  for (int i = 2; i < band.SegmentCount(); ++i) band.set_dt(i, band.SegmentLength(i) / 0.5);
  std::vector<Pose2> before;
  for (int i = 0; i < band.PoseCount(); ++i) before.push_back(band.pose(i));
  std::vector<double> dts;
  for (int i = 0; i < band.SegmentCount(); ++i) dts.push_back(band.dt(i));

  EXPECT_EQ(band.LimitSegmentSpeeds(1.5, 1.0), 2);
  EXPECT_NEAR(band.SegmentSpeed(0), 1.5, 1e-12);
  EXPECT_NEAR(band.SegmentSpeed(1), -1.0, 1e-12);
  for (int i = 2; i < band.SegmentCount(); ++i) EXPECT_EQ(band.dt(i), dts[static_cast<std::size_t>(i)]) << i;
  for (int i = 0; i < band.PoseCount(); ++i) {
    EXPECT_EQ(band.pose(i).x(), before[static_cast<std::size_t>(i)].x()) << i;
    EXPECT_EQ(band.pose(i).y(), before[static_cast<std::size_t>(i)].y()) << i;
    EXPECT_EQ(band.pose(i).theta(), before[static_cast<std::size_t>(i)].theta()) << i;
  }
  // Within the limits now: nothing more to do. A forbidden gear (limit 0) is left alone.
  EXPECT_EQ(band.LimitSegmentSpeeds(1.5, 1.0), 0);
  band.set_dt(1, 0.1);
  EXPECT_EQ(band.LimitSegmentSpeeds(1.5, 0.0), 0);
  EXPECT_EQ(band.dt(1), 0.1);
}

TEST(TimedElasticBand, InitFromPathRejectsBadPaths) {
  TebOptions o;
  TimedElasticBand band;
  EXPECT_FALSE(band.InitFromPath(Pose2(), Pose2(1, 0, 0), Path(), o).ok());
  Path p;
  p.poses = {{Pose2(0, 0, 0), Direction::kForward},
             {Pose2(std::numeric_limits<double>::infinity(), 0, 0), Direction::kForward}};
  EXPECT_FALSE(band.InitFromPath(Pose2(), Pose2(1, 0, 0), p, o).ok());
  EXPECT_TRUE(band.empty());
  // Finite poses whose gaps overflow: refused (the thinning would never end), not looped on.
  Path huge;
  o.max_samples = 20;
  for (int k = 0; k < 40; ++k) huge.poses.push_back({Pose2(k % 2 ? 1e308 : -1e308, 0, 0), Direction::kForward});
  EXPECT_FALSE(band.InitFromPath(Pose2(), Pose2(1, 0, 0), huge, o).ok());
}

// ---- Feasibility ----

OccupancyGrid Grid() { return OccupancyGrid(200, 100, 0.1, Pose2(-2.0, -5.0, 0.0)); }

TEST(Feasibility, FreeStraightBandIsFeasible) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(6, 0, 0), o);
  const FeasibilityReport r = CheckFeasibility(band, Grid(), o);
  EXPECT_TRUE(r.feasible()) << r.why;
  EXPECT_GT(r.collision_checks, r.checked_poses);  // interpolated between poses
}

TEST(Feasibility, SegmentCrossingAThinWallIsFound) {
  // Two poses either side of a one-cell wall with a gap in the sampling: only the interpolation
  // between them sees the wall.
  TebOptions o;
  o.footprint = Footprint{0.1, 0.1, 0.2};  // a small body, so that the poses themselves are clear
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(6, 0, 0), o);
  OccupancyGrid grid = Grid();
  const double x = 0.5 * (band.pose(1).x() + band.pose(2).x());
  for (int y = 0; y < grid.height(); ++y) grid.Set(grid.WorldToCell({x, 0.0}).x, y, CellState::kOccupied);
  EXPECT_FALSE(FootprintCollides(grid, o.footprint, band.pose(1)));
  EXPECT_FALSE(FootprintCollides(grid, o.footprint, band.pose(2)));
  const FeasibilityReport r = CheckFeasibility(band, grid, o);
  EXPECT_EQ(r.status, FeasibilityStatus::kCollision) << r.why;
  EXPECT_EQ(r.segment, 1);
}

TEST(Feasibility, LookaheadExtendsTheCheck) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(10, 0, 0), o);
  OccupancyGrid grid = Grid();
  for (int y = 0; y < grid.height(); ++y) grid.Set(grid.WorldToCell({5.0, 0.0}).x, y, CellState::kOccupied);
  o.feasibility.lookahead_m = 0.0;  // 5 poses: about 1.8 m
  EXPECT_TRUE(CheckFeasibility(band, grid, o).feasible());
  o.feasibility.lookahead_m = 6.0;
  EXPECT_EQ(CheckFeasibility(band, grid, o).status, FeasibilityStatus::kCollision);
}

TEST(Feasibility, CollisionLookaheadChecksOnlyTheFootprintFurtherOn) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(10, 0, 0), o);
  OccupancyGrid grid = Grid();
  for (int y = 0; y < grid.height(); ++y) grid.Set(grid.WorldToCell({7.0, 0.0}).x, y, CellState::kOccupied);
  o.feasibility.lookahead_m = 3.0;
  EXPECT_TRUE(CheckFeasibility(band, grid, o).feasible());
  o.feasibility.collision_lookahead_m = 8.0;  // the wall at 7 m is now seen
  const FeasibilityReport r = CheckFeasibility(band, grid, o);
  EXPECT_EQ(r.status, FeasibilityStatus::kCollision) << r.why;
  // A segment beyond 3 m that is far too fast does not fail: limits are checked over 3 m only.
  grid = Grid();
  TimedElasticBand fast = band;
  const int far = fast.SegmentCount() - 2;
  fast.set_dt(far, fast.dt(far) / 3.0);
  EXPECT_TRUE(CheckFeasibility(fast, grid, o).feasible());
  o.feasibility.lookahead_m = 9.9;
  EXPECT_EQ(CheckFeasibility(fast, grid, o).status, FeasibilityStatus::kVelocityLimit);
  o.feasibility.collision_lookahead_m = -1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("collision_lookahead_m"), std::string::npos) << why;
}

TEST(Feasibility, LimitsAndNonFinite) {
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(6, 0, 0), o);
  const OccupancyGrid grid = Grid();
  TimedElasticBand fast = band;
  fast.set_dt(1, fast.dt(1) / 2.0);  // twice the speed limit
  EXPECT_EQ(CheckFeasibility(fast, grid, o).status, FeasibilityStatus::kVelocityLimit);
  TimedElasticBand sharp = band;
  sharp.set_pose(1, Pose2(sharp.pose(1).x(), 0.0, 0.8));  // 0.8 rad in 0.46 m: radius ~0.6 m
  const FeasibilityReport r = CheckFeasibility(sharp, grid, o);
  EXPECT_EQ(r.status, FeasibilityStatus::kTurningRadius) << r.why;
  EXPECT_EQ(r.segment, 0);
  TimedElasticBand broken = band;
  broken.set_dt(2, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(CheckFeasibility(broken, grid, o).status, FeasibilityStatus::kNonFinite);
  broken = band;
  broken.set_pose(3, Pose2(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  EXPECT_EQ(CheckFeasibility(broken, grid, o).status, FeasibilityStatus::kNonFinite);
  broken = band;
  broken.set_dt(0, 0.0);
  EXPECT_EQ(CheckFeasibility(broken, grid, o).status, FeasibilityStatus::kNonPositiveTime);
  EXPECT_EQ(CheckFeasibility(TimedElasticBand(), grid, o).status, FeasibilityStatus::kInvalidInput);
  // Reversing is a velocity violation when the model forbids it.
  TimedElasticBand back;
  back.InitStraightLine(Pose2(3, 0, 0), Pose2(0, 0, 0), o);
  EXPECT_TRUE(CheckFeasibility(back, grid, o).feasible());
  o.model.max_reverse_speed_mps = 0.0;
  EXPECT_EQ(CheckFeasibility(back, grid, o).status, FeasibilityStatus::kVelocityLimit);
}

TEST(Feasibility, SidewaysMotionWhenTheNonHolonomicCheckIsOn) {
  // A band that crabs sideways (headings 0, moving along +y) has no speed-sign or turning-radius
  // violation; only the non-holonomic check (off by default) finds it.
  TebOptions o;
  TimedElasticBand crab;
  crab.InitStraightLine(Pose2(0, 0, 0), Pose2(6, 0, 0), o);
  for (int i = 0; i < crab.PoseCount(); ++i) crab.set_pose(i, Pose2(0.0, 0.3 * i, 0.0));
  const OccupancyGrid grid = Grid();
  EXPECT_TRUE(CheckFeasibility(crab, grid, o).feasible());
  o.feasibility.nonholonomic_tolerance_rad = 0.35;
  const FeasibilityReport r = CheckFeasibility(crab, grid, o);
  EXPECT_EQ(r.status, FeasibilityStatus::kNonHolonomic) << r.why;
  EXPECT_EQ(r.segment, 0);
  // An arc driven forwards or backwards is fine: its chord is the mean heading.
  TimedElasticBand arc;
  arc.InitStraightLine(Pose2(0, 0, 0), Pose2(6, 0, 0), o);
  const double radius = 5.0, step = arc.SegmentLength(0) / radius;  // the straight band's speeds
  for (int i = 0; i < arc.PoseCount(); ++i) {
    const double a = step * i;
    arc.set_pose(i, Pose2(radius * std::sin(a), radius * (1 - std::cos(a)), a));
  }
  EXPECT_TRUE(CheckFeasibility(arc, grid, o).feasible()) << CheckFeasibility(arc, grid, o).why;
  TimedElasticBand back;
  back.InitStraightLine(Pose2(3, 0, 0), Pose2(0, 0, 0), o);
  EXPECT_TRUE(CheckFeasibility(back, grid, o).feasible());
  TebOptions bad;
  bad.feasibility.nonholonomic_tolerance_rad = 0.0;
  EXPECT_FALSE(bad.feasibility.IsValid(nullptr));
}

// ---- Command ----

TEST(Command, AckermannSteeringFromTheFirstSegment) {
  const AckermannModel m = AckermannModel::Hunter2();
  TebOptions o;
  TimedElasticBand band;
  band.InitStraightLine(Pose2(0, 0, 0), Pose2(5, 0, 0), o);
  // First segment: an arc of radius 3 m driven at 1 m/s.
  const double r = 3.0, a = 0.15, len = 2.0 * r * std::sin(a / 2.0);
  band.set_pose(1, Pose2(r * std::sin(a), r * (1 - std::cos(a)), a));
  band.set_dt(0, len / 1.0);
  const TebCommand c = ExtractCommand(band, m);
  EXPECT_FALSE(c.stop);
  EXPECT_NEAR(c.speed_mps, 1.0, 1e-9);
  EXPECT_NEAR(c.omega_radps, a / band.dt(0), 1e-9);
  EXPECT_NEAR(c.steering_rad, std::atan(m.wheelbase_m * c.omega_radps / c.speed_mps), 1e-12);
  // Too sharp: clamped to the steering limit.
  band.set_pose(1, Pose2(0.3, 0.0, 1.0));
  EXPECT_NEAR(ExtractCommand(band, m).steering_rad, m.max_steering_rad, 1e-12);
  // Reversing along a left arc (heading grows while backing up): negative speed, and the
  // steering that curves the car that way.
  band.set_pose(1, Pose2(-r * std::sin(a), r * (1 - std::cos(a)), -a));
  const TebCommand back = ExtractCommand(band, m);
  EXPECT_LT(back.speed_mps, 0.0);
  EXPECT_NEAR(back.steering_rad, std::atan(m.wheelbase_m * back.omega_radps / back.speed_mps), 1e-12);
  // Faster than the model allows: the speed is clamped, the band's curvature kept.
  band.set_pose(1, Pose2(r * std::sin(a), r * (1 - std::cos(a)), a));
  band.set_dt(0, len / (2.0 * m.max_speed_mps));
  const TebCommand capped = ExtractCommand(band, m);
  EXPECT_NEAR(capped.speed_mps, m.max_speed_mps, 1e-12);
  const double curvature = band.SegmentAngularSpeed(0) / band.SegmentSpeed(0);
  EXPECT_NEAR(capped.steering_rad, std::atan(m.wheelbase_m * curvature), 1e-12);
  EXPECT_NEAR(capped.omega_radps, curvature * m.max_speed_mps, 1e-12);
  // At a standstill the wheels are steered ahead for the band's turn, with the sign that makes
  // it in the band's direction: reversing, a positive yaw rate needs negative steering.
  band.set_dt(0, 0.3);
  band.set_pose(1, Pose2(0.0001, 0.0, 0.05));
  const TebCommand creep = ExtractCommand(band, m);
  EXPECT_GT(creep.speed_mps, 0.0);
  EXPECT_NEAR(creep.steering_rad, m.max_steering_rad, 1e-12);
  band.set_pose(1, Pose2(-0.0001, 0.0, 0.05));
  const TebCommand creep_back = ExtractCommand(band, m);
  EXPECT_LT(creep_back.speed_mps, 0.0);
  EXPECT_NEAR(creep_back.steering_rad, -m.max_steering_rad, 1e-12);
  // Reversing forbidden: the speed is clamped to zero, and so is the yaw rate at that speed.
  AckermannModel forward_only = m;
  forward_only.max_reverse_speed_mps = 0.0;
  band.set_pose(1, Pose2(-0.3, 0.0, 0.05));
  const TebCommand refused = ExtractCommand(band, forward_only);
  EXPECT_EQ(refused.speed_mps, 0.0);
  EXPECT_EQ(refused.omega_radps, 0.0);
  // Nothing to follow.
  EXPECT_TRUE(ExtractCommand(TimedElasticBand(), m).stop);
  band.set_dt(0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(ExtractCommand(band, m).stop);
  EXPECT_TRUE(StopCommand("infeasible").stop);
  EXPECT_EQ(StopCommand("infeasible").speed_mps, 0.0);
}

}  // namespace
}  // namespace rteb
