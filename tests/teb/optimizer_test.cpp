// Behaviour of the optimiser on the scenarios of issue 6.
#include "rteb/teb/teb_optimizer.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "rteb/core/collision.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "teb_scenarios.hpp"

namespace rteb {
namespace {

using teb_test::Disc;
using teb_test::DiscField;

// A free 30 m x 30 m grid centred on the origin.
OccupancyGrid FreeGrid() { return OccupancyGrid(300, 300, 0.1, Pose2(-15.0, -15.0, 0.0)); }

TebRequest Request(const Pose2& start, const Pose2& goal, const Field2D& field, const OccupancyGrid& grid) {
  TebRequest r;
  r.start = start;
  r.goal = goal;
  r.clearance = &field;
  r.grid = &grid;
  return r;
}

// Time-optimal rest-to-rest time over a straight distance with speed and acceleration limits.
double TimeOptimal(double distance, double v_max, double a_max) {
  const double ramp = v_max * v_max / a_max;  // accelerate and brake
  if (distance >= ramp) return 2.0 * v_max / a_max + (distance - ramp) / v_max;
  return 2.0 * std::sqrt(distance / a_max);
}

TEST(TebOptimizer, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(TebOptions().IsValid(&why)) << why;
  EXPECT_TRUE(FeasibilityOptions().IsValid(&why)) << why;
}

TEST(TebOptimizer, InvalidOptionsNameTheField) {
  TebOptions o;
  o.dt_hysteresis_s = 0.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("dt_hysteresis_s"), std::string::npos) << why;
  o = TebOptions();
  o.weight_obstacle = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("weight_obstacle"), std::string::npos) << why;
  o = TebOptions();
  o.model.wheelbase_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("wheelbase_m"), std::string::npos) << why;
  EXPECT_THROW(TebOptimizer{o}, std::invalid_argument);
  // A max_samples that would overflow the band's reservations is refused, not attempted.
  o = TebOptions();
  o.max_samples = std::numeric_limits<int>::max();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_samples"), std::string::npos) << why;
  EXPECT_THROW(TebOptimizer{o}, std::invalid_argument);
}

TEST(TebOptimizer, StraightLineIsNearTimeOptimal) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptimizer opt;
  const TebSummary s = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid));
  ASSERT_EQ(s.status, TebStatus::kFeasible) << s.BriefReport();
  const AckermannModel& m = opt.options().model;
  const double t_opt = TimeOptimal(10.0, m.max_speed_mps, m.max_accel_mps2);
  const double t = opt.band().TotalTime();
  EXPECT_NEAR(t, t_opt, 0.05 * t_opt);
}

// Without its speed term the band drives as fast as the time term wants, far above the limit:
// the check fails on the speed, and the retiming (on by default) slows the band down to the
// limits without moving a pose, after which the same band is feasible.
TEST(TebOptimizer, TooFastBandIsRetimedToTheSpeedLimits) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptions o;
  o.weight_max_velocity = 0.0;
  o.retime_speed_violations = false;
  TebOptimizer plain(o);
  const TebSummary s0 = plain.Optimize(Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid));
  ASSERT_EQ(s0.status, TebStatus::kInfeasible) << s0.BriefReport();
  EXPECT_EQ(s0.feasibility.status, FeasibilityStatus::kVelocityLimit) << s0.BriefReport();
  EXPECT_EQ(s0.retimed_segments, 0);

  o.retime_speed_violations = true;
  TebOptimizer retimed(o);
  const TebSummary s1 = retimed.Optimize(Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid));
  ASSERT_EQ(s1.status, TebStatus::kFeasible) << s1.BriefReport();
  EXPECT_GT(s1.retimed_segments, 0);
  const TimedElasticBand& a = plain.band();
  const TimedElasticBand& b = retimed.band();
  ASSERT_EQ(a.PoseCount(), b.PoseCount());
  const double v_max = o.model.max_speed_mps;
  for (int i = 0; i < b.SegmentCount(); ++i) {
    EXPECT_LE(std::abs(b.SegmentSpeed(i)), v_max * (1.0 + 1e-12)) << i;
    EXPECT_EQ(b.pose(i).x(), a.pose(i).x()) << i;
    EXPECT_EQ(b.pose(i).y(), a.pose(i).y()) << i;
  }
  EXPECT_GT(b.TotalTime(), a.TotalTime());
  EXPECT_NE(s1.BriefReport().find("slowed to the speed limits"), std::string::npos) << s1.BriefReport();
}

// A passage 1.5 m wide leaves a 0.75 m wide body 0.375 m a side minus the circles' overhang,
// less than the 0.5 m margin: with the full margin the band is pushed from both walls; with the
// margins scaled to what the passage leaves, the obstacle term is quiet on the centre line.
TEST(TebOptimizer, ObstacleMarginScaleIsValidatedAndLowersTheObstacleCost) {
  OccupancyGrid grid = FreeGrid();
  std::vector<Disc> discs;
  for (double x = -1.0; x <= 1.0; x += 0.1) {
    discs.push_back({Eigen::Vector2d(x, 0.85), 0.1});
    discs.push_back({Eigen::Vector2d(x, -0.85), 0.1});
  }
  const DiscField field(discs);
  TebRequest r = Request(Pose2(-3, 0, 0), Pose2(3, 0, 0), field, grid);
  TebOptimizer full;
  const TebSummary s_full = full.Optimize(r);
  ASSERT_TRUE(s_full.status == TebStatus::kFeasible || s_full.status == TebStatus::kInfeasible) << s_full.BriefReport();
  r.obstacle_margin_scale = 0.2;
  TebOptimizer scaled;
  const TebSummary s_scaled = scaled.Optimize(r);
  ASSERT_TRUE(s_scaled.status == TebStatus::kFeasible || s_scaled.status == TebStatus::kInfeasible)
      << s_scaled.BriefReport();
  EXPECT_LT(s_scaled.final_cost, s_full.final_cost);
  for (double bad : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    r.obstacle_margin_scale = bad;
    TebOptimizer o;
    const TebSummary s = o.Optimize(r);
    EXPECT_EQ(s.status, TebStatus::kInvalidInput) << bad;
    EXPECT_NE(s.message.find("obstacle_margin_scale"), std::string::npos) << s.message;
  }
}

// The smallest turning radius over the band's segments, relative to rho_min.
double MinRadiusRatio(const TimedElasticBand& band, double rho_min) {
  double worst = std::numeric_limits<double>::infinity();
  for (int i = 0; i < band.SegmentCount(); ++i) worst = std::min(worst, band.SegmentTurningRadius(i) / rho_min);
  return worst;
}

TEST(TebOptimizer, RandomPairsRespectTurningRadius) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dist(4.0, 10.0), bearing(-1.0, 1.0), turn(-1.0, 1.0), heading(-kPi, kPi);
  TebOptimizer opt;
  const double rho_min = opt.options().model.MinTurningRadius();
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 start(0.0, 0.0, heading(rng));
    const double d = dist(rng), b = start.theta() + bearing(rng);
    const Pose2 goal(d * std::cos(b), d * std::sin(b), b + turn(rng));
    TebRequest req = Request(start, goal, field, grid);
    req.force_reinit = true;
    const TebSummary s = opt.Optimize(req);
    ASSERT_NE(s.status, TebStatus::kInvalidInput) << s.message;
    const double ratio = MinRadiusRatio(opt.band(), rho_min);
    EXPECT_GE(ratio, 0.95) << "trial " << trial << ": start " << start << " goal " << goal;
  }
}

// Smallest clearance of the covering circles along the band, sampled `per_segment` times per
// segment (poses interpolated), metres.
double MinCircleClearance(const TimedElasticBand& band, const Field2D& field, const TebOptions& o, int per_segment) {
  const auto circles = o.footprint.CoveringCircles(o.footprint_circles);
  double worst = std::numeric_limits<double>::infinity();
  for (int i = 0; i < band.SegmentCount(); ++i) {
    for (int k = 0; k <= per_segment; ++k) {
      const Pose2 p = InterpolatePose(band.pose(i), band.pose(i + 1), static_cast<double>(k) / per_segment);
      for (const Circle& c : circles) {
        const Eigen::Vector2d center = p.Transform(c.center_m);
        worst = std::min(worst, field(center.x(), center.y()) - c.radius_m);
      }
    }
  }
  return worst;
}

TEST(TebOptimizer, RoundObstacleKeepsClearance) {
  const OccupancyGrid grid = FreeGrid();
  // On the straight line from the start to the goal, slightly off-centre so that the band has a
  // side to pass on (an exactly symmetric field has no lateral gradient on the line).
  const DiscField field({{Eigen::Vector2d(5.0, 0.15), 0.5}});
  TebOptimizer opt;
  const TebSummary s = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  const double clearance = MinCircleClearance(opt.band(), field, opt.options(), 10);
  EXPECT_GE(clearance, opt.options().min_obstacle_dist_m - 0.02) << s.BriefReport();
}

// Signed speeds of every segment.
std::vector<double> Speeds(const TimedElasticBand& band) {
  std::vector<double> v;
  for (int i = 0; i < band.SegmentCount(); ++i) v.push_back(band.SegmentSpeed(i));
  return v;
}

TEST(TebOptimizer, GoalBehindDrivesBackwardsWhenAllowed) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptimizer opt;
  const TebSummary s = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(-3, 0, 0), field, grid));
  ASSERT_EQ(s.status, TebStatus::kFeasible) << s.BriefReport();
  for (double v : Speeds(opt.band())) EXPECT_LT(v, 0.0);
  EXPECT_NEAR(opt.band().Length(), 3.0, 0.05);
  const TebCommand cmd = opt.Command();
  EXPECT_FALSE(cmd.stop);
  EXPECT_LT(cmd.speed_mps, 0.0);
}

TEST(TebOptimizer, GoalBehindNeverReversesWhenForbidden) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptions o;
  o.model.max_reverse_speed_mps = 0.0;
  TebOptimizer opt(o);
  const TebSummary s = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(-3, 0, 0), field, grid));
  ASSERT_NE(s.status, TebStatus::kInvalidInput) << s.BriefReport();
  ASSERT_NE(s.status, TebStatus::kSolverFailure) << s.BriefReport();
  // No segment moves backwards along its heading by more than 2 cm (the allowed case above
  // drives 3 m backwards). From a straight line that points behind the robot the local optimiser
  // cannot find the forward loop; what it leaves may crawl sideways (a non-holonomic violation)
  // and is then reported infeasible — that is the case recovery exists for.
  const TimedElasticBand& band = opt.band();
  double backwards = 0.0;
  for (int i = 0; i < band.SegmentCount(); ++i) {
    const Pose2 a = band.pose(i), b = band.pose(i + 1);
    const double along = (b.position() - a.position()).dot(a.heading());
    EXPECT_GE(along, -0.02) << "segment " << i;
    backwards += std::max(0.0, -along);
  }
  EXPECT_LT(backwards, 0.1) << s.BriefReport();
}

TEST(TebOptimizer, WallAcrossCorridorIsInfeasible) {
  // A 4 m wide corridor along x, closed by a wall at x = 2.5 m.
  const std::vector<teb_test::Box> boxes = {
      {Eigen::Vector2d(-15, 2.0), Eigen::Vector2d(15, 2.5)},
      {Eigen::Vector2d(-15, -2.5), Eigen::Vector2d(15, -2.0)},
      {Eigen::Vector2d(2.5, -2.0), Eigen::Vector2d(2.8, 2.0)},
  };
  OccupancyGrid grid = FreeGrid();
  teb_test::RasterizeBoxes(boxes, &grid);
  const teb_test::BoxField field(boxes);
  TebOptimizer opt;
  const TebSummary s = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(6, 0, 0), field, grid));
  EXPECT_EQ(s.status, TebStatus::kInfeasible) << s.BriefReport();
  EXPECT_FALSE(s.feasibility.feasible()) << s.feasibility.why;
  EXPECT_TRUE(opt.Command().stop);
  // The same corridor without the wall is feasible.
  OccupancyGrid open_grid = FreeGrid();
  teb_test::RasterizeBoxes({boxes[0], boxes[1]}, &open_grid);
  const teb_test::BoxField open_field({boxes[0], boxes[1]});
  TebOptimizer opt2;
  const TebSummary s2 = opt2.Optimize(Request(Pose2(0, 0, 0), Pose2(6, 0, 0), open_field, open_grid));
  EXPECT_EQ(s2.status, TebStatus::kFeasible) << s2.BriefReport();
}

TEST(TebOptimizer, WarmStartNeedsFewerIterations) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({{Eigen::Vector2d(5.0, 1.3), 0.5}});
  const Pose2 goal(10.0, 2.0, 0.0);
  TebOptimizer warm;
  const TebSummary first = warm.Optimize(Request(Pose2(0, 0, 0), goal, field, grid));
  ASSERT_EQ(first.status, TebStatus::kFeasible) << first.BriefReport();
  EXPECT_FALSE(first.warm_started);
  // One simulated control step of 0.4 s along the band: past its first pose.
  double t = 0.4;
  int seg = 0;
  while (seg + 1 < warm.band().SegmentCount() && t > warm.band().dt(seg)) t -= warm.band().dt(seg++);
  const Pose2 robot = InterpolatePose(warm.band().pose(seg), warm.band().pose(seg + 1), t / warm.band().dt(seg));
  TebRequest req = Request(robot, goal, field, grid);
  req.start_v_mps = warm.band().SegmentSpeed(seg);
  req.start_omega_radps = warm.band().SegmentAngularSpeed(seg);
  const TebSummary second = warm.Optimize(req);
  ASSERT_EQ(second.status, TebStatus::kFeasible) << second.BriefReport();
  EXPECT_TRUE(second.warm_started);
  EXPECT_GE(second.pruned_poses, 1);
  EXPECT_EQ(warm.band().start(), robot);
  TebOptimizer cold;
  const TebSummary reference = cold.Optimize(req);
  ASSERT_EQ(reference.status, TebStatus::kFeasible) << reference.BriefReport();
  EXPECT_FALSE(reference.warm_started);
  EXPECT_LT(second.inner_iterations, reference.inner_iterations)
      << "warm: " << second.BriefReport() << "\ncold: " << reference.BriefReport();
}

TEST(TebOptimizer, GoalJumpOrRobotFarFromTheBandReinitialises) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptimizer opt;
  ASSERT_TRUE(opt.Optimize(Request(Pose2(0, 0, 0), Pose2(8, 0, 0), field, grid)).IsSolutionUsable());
  const TebSummary near = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(8.3, 0.2, 0), field, grid));
  EXPECT_TRUE(near.warm_started);
  EXPECT_EQ(opt.band().goal(), Pose2(8.3, 0.2, 0));
  const TebSummary jump = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(4, 5, 1.5), field, grid));
  EXPECT_FALSE(jump.warm_started);
  EXPECT_EQ(opt.band().goal(), Pose2(4, 5, 1.5));
  // The same goal, the robot relocalised 5 m from the band: not warm-started either.
  ASSERT_TRUE(opt.Optimize(Request(Pose2(0.1, 0.05, 0), Pose2(4, 5, 1.5), field, grid)).warm_started);
  const TebSummary moved = opt.Optimize(Request(Pose2(5.1, 0.05, 0), Pose2(4, 5, 1.5), field, grid));
  EXPECT_FALSE(moved.warm_started);
  EXPECT_EQ(opt.band().start(), Pose2(5.1, 0.05, 0));
}

TEST(TebOptimizer, InvalidInputIsReported) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptimizer opt;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expect_invalid = [&](const TebRequest& r, const std::string& word) {
    const TebSummary s = opt.Optimize(r);
    EXPECT_EQ(s.status, TebStatus::kInvalidInput) << s.BriefReport();
    EXPECT_NE(s.message.find(word), std::string::npos) << s.message;
    EXPECT_TRUE(opt.Command().stop);
  };
  expect_invalid(Request(Pose2(nan, 0, 0), Pose2(5, 0, 0), field, grid), "start");
  expect_invalid(Request(Pose2(0, 0, 0), Pose2(5, 0, nan), field, grid), "goal");
  expect_invalid(Request(Pose2(0, 0, 0), Pose2(40, 0, 0), field, grid), "outside the map");
  expect_invalid(Request(Pose2(-20, 0, 0), Pose2(5, 0, 0), field, grid), "outside the map");
  TebRequest r = Request(Pose2(0, 0, 0), Pose2(5, 0, 0), field, grid);
  r.start_v_mps = nan;
  expect_invalid(r, "velocity");
  r = Request(Pose2(0, 0, 0), Pose2(5, 0, 0), field, grid);
  r.clearance = nullptr;
  expect_invalid(r, "clearance");
  r = Request(Pose2(0, 0, 0), Pose2(5, 0, 0), field, grid);
  r.grid = nullptr;
  expect_invalid(r, "grid");
  Path path;
  path.poses = {{Pose2(0, 0, 0), Direction::kForward}, {Pose2(nan, 0, 0), Direction::kForward}};
  r = Request(Pose2(0, 0, 0), Pose2(5, 0, 0), field, grid);
  r.initial_path = &path;
  expect_invalid(r, "initial_path");
  const std::vector<Eigen::Vector2d> via = {Eigen::Vector2d(nan, 1.0)};
  r = Request(Pose2(0, 0, 0), Pose2(5, 0, 0), field, grid);
  r.via_points = &via;
  expect_invalid(r, "via_points");
  // Nothing was optimised: the band is still empty.
  EXPECT_TRUE(opt.band().empty());
}

TEST(TebOptimizer, MaxSamplesBoundsAFarGoal) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptions o;
  o.max_samples = 20;
  TebOptimizer opt(o);
  const TebSummary s = opt.Optimize(Request(Pose2(-14, 0, 0), Pose2(14, 0, 0), field, grid));  // 62 poses at dt_ref
  EXPECT_LE(opt.band().PoseCount(), 20) << s.BriefReport();
  EXPECT_EQ(opt.band().goal(), Pose2(14, 0, 0));
}

TEST(TebOptimizer, MovedViaPointMovesTheBand) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  std::vector<Eigen::Vector2d> via = {Eigen::Vector2d(5.0, 1.5)};
  TebOptimizer opt;
  TebRequest r = Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid);
  r.via_points = &via;
  ASSERT_TRUE(opt.Optimize(r).IsSolutionUsable());
  // The same pose is nearest to the mirrored via-point, so only its coordinates change.
  via[0] = Eigen::Vector2d(5.0, -1.5);
  const TebSummary moved = opt.Optimize(r);
  EXPECT_GE(moved.problem_builds, 1);  // the via-point's term is built anew
  for (int cycle = 0; cycle < 2; ++cycle) ASSERT_TRUE(opt.Optimize(r).IsSolutionUsable());
  // The band crossed over to the new point's side (the old term would hold it at y > 0).
  int mid = 0;
  for (int i = 1; i < opt.band().PoseCount(); ++i)
    if (std::abs(opt.band().pose(i).x() - 5.0) < std::abs(opt.band().pose(mid).x() - 5.0)) mid = i;
  EXPECT_LT(opt.band().pose(mid).y(), -0.3);
}

// The test above passes through rebuilds the band's growth would make anyway. Here nothing but
// the via-point's coordinates changes between the cycles (a fixed pose count, the same storage,
// the same associated pose), so only the moved point itself can make the problem be rebuilt.
TEST(TebOptimizer, MovedViaPointAloneRebuildsTheProblem) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  std::vector<Eigen::Vector2d> via = {Eigen::Vector2d(5.0, 1.5)};
  TebOptions o;
  o.min_samples = o.max_samples = 21;  // pose 10 lies at x = 5
  TebOptimizer opt(o);
  TebRequest r = Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid);
  r.via_points = &via;
  ASSERT_TRUE(opt.Optimize(r).IsSolutionUsable());
  ASSERT_TRUE(opt.Optimize(r).IsSolutionUsable());
  const double y_before = opt.band().pose(10).y();
  ASSERT_GT(y_before, 0.5);  // pulled up towards the via-point
  via[0] = Eigen::Vector2d(5.0, -1.5);
  const TebSummary moved = opt.Optimize(r);
  ASSERT_TRUE(moved.IsSolutionUsable()) << moved.BriefReport();
  EXPECT_EQ(moved.problem_builds, 1);
  EXPECT_LT(opt.band().pose(10).y(), y_before - 0.5);  // and pulled down by the moved term
}

TEST(TebOptimizer, ViaPointAttractsTheBand) {
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  const std::vector<Eigen::Vector2d> via = {Eigen::Vector2d(5.0, 1.5)};
  TebOptimizer opt;
  TebRequest r = Request(Pose2(0, 0, 0), Pose2(10, 0, 0), field, grid);
  r.via_points = &via;
  const TebSummary s = opt.Optimize(r);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  double nearest = 1e9;
  for (int i = 0; i < opt.band().PoseCount(); ++i)
    nearest = std::min(nearest, (opt.band().pose(i).position() - via[0]).norm());
  EXPECT_LT(nearest, 1.0);  // the straight band passes 1.5 m away
}

TEST(TebOptimizer, InitFromPathKeepsTheCusp) {
  // A recovery path: forwards 3 m, then backwards diagonally to the goal.
  Path path;
  for (int i = 0; i <= 10; ++i) path.poses.push_back({Pose2(0.3 * i, 0.0, 0.0), Direction::kForward});
  path.poses.back().direction = Direction::kReverse;
  const double rho = 2.0;
  for (int i = 1; i <= 10; ++i) {
    const double a = 0.08 * i;  // reversing while turning: heading grows, the car moves back-left
    path.poses.push_back({Pose2(3.0 - rho * std::sin(a), rho * (1.0 - std::cos(a)), a), Direction::kReverse});
  }
  const OccupancyGrid grid = FreeGrid();
  const DiscField field({});
  TebOptimizer opt;
  TebRequest r = Request(path.poses.front().pose, path.poses.back().pose, field, grid);
  r.initial_path = &path;
  const TebSummary s = opt.Optimize(r);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.BriefReport();
  const std::vector<double> v = Speeds(opt.band());
  EXPECT_GT(v.front(), 0.0);
  EXPECT_LT(v.back(), 0.0);
  EXPECT_GE(MinRadiusRatio(opt.band(), opt.options().model.MinTurningRadius()), 0.95);
}

}  // namespace
}  // namespace rteb

namespace rteb {
namespace {

TEST(TebOptimizer, RoundObstacleOnADistanceMap) {
  // The same scenario on a rasterised grid, the clearance read from rteb::DistanceMap.
  // DistanceMap measures between cell centres, which overstates the clearance to a cell's
  // boundary by up to half a cell; the band is checked against the exact disc with that slack.
  const std::vector<Disc> discs = {{Eigen::Vector2d(5.0, 0.15), 0.5}};
  OccupancyGrid grid = FreeGrid();
  teb_test::RasterizeDiscs(discs, &grid);
  DistanceMap map;
  ASSERT_TRUE(map.Build(grid).ok());
  TebOptimizer opt;
  const TebSummary s = opt.Optimize(Request(Pose2(0, 0, 0), Pose2(10, 0, 0), map.DistanceField(), grid));
  ASSERT_EQ(s.status, TebStatus::kFeasible) << s.BriefReport();
  const DiscField exact(discs);
  const double clearance = MinCircleClearance(opt.band(), exact, opt.options(), 10);
  EXPECT_GE(clearance, opt.options().min_obstacle_dist_m - 0.02 - 0.5 * grid.resolution()) << s.BriefReport();
}

}  // namespace
}  // namespace rteb

namespace rteb {
namespace {

TEST(TebOptimizer, RecoveryPathBandIsFeasible) {
  // The planner's recovery case (BM_TebRecovery): the straight band runs into the wall and is
  // infeasible; the band initialised from the recovery path through the opening is feasible and
  // keeps clear of the wall.
  const teb_test::RecoveryWorld world;
  DistanceMap map;
  ASSERT_TRUE(map.Build(world.grid).ok());
  TebOptimizer straight;
  const TebSummary s1 = straight.Optimize(Request(world.start, world.goal, map.DistanceField(), world.grid));
  EXPECT_EQ(s1.status, TebStatus::kInfeasible) << s1.BriefReport();
  TebOptimizer recovered;
  TebRequest r = Request(world.start, world.goal, map.DistanceField(), world.grid);
  r.initial_path = &world.path;
  const TebSummary s2 = recovered.Optimize(r);
  ASSERT_EQ(s2.status, TebStatus::kFeasible) << s2.BriefReport();
  const TimedElasticBand& band = recovered.band();
  for (int i = 0; i < band.PoseCount(); ++i)
    EXPECT_FALSE(FootprintCollides(world.grid, recovered.options().footprint, band.pose(i))) << "pose " << i;
  EXPECT_GE(MinRadiusRatio(band, recovered.options().model.MinTurningRadius()), 0.95);
}

}  // namespace
}  // namespace rteb
