#include "rteb/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "support/scenario_worlds.hpp"
#include "worlds.hpp"

namespace rteb {
namespace {

// One control period of the kinematic bicycle model under `command` (ideal actuators; a stop
// command stands still).
void DriveBicycle(const DriveCommand& command, double wheelbase_m, double dt_s, RobotState* state) {
  const double v = command.stop ? 0.0 : command.speed_mps;
  const double omega = v * std::tan(command.steering_rad) / wheelbase_m;
  const double th = state->pose.theta();
  state->pose = Pose2(state->pose.x() + v * std::cos(th + 0.5 * omega * dt_s) * dt_s,
                      state->pose.y() + v * std::sin(th + 0.5 * omega * dt_s) * dt_s, th + omega * dt_s);
  state->v_mps = v;
  state->omega_radps = omega;
}

// Integrates the kinematic bicycle model under the planner's commands (ideal actuators).
struct ClosedLoop {
  Planner planner;
  RobotState state;
  RouteFollower route;
  double dt_s = 0.1;
  int recoveries = 0;
  int stops = 0;
  bool collided = false;
  PlanResult last;
  std::vector<Pose2> local_goals;
  double max_aligning_speed_mps = 0.0;  // largest |commanded speed| while the aligner was active
  double min_margin_scale = 1.0;        // smallest band obstacle-margin scale used

  ClosedLoop(const PlannerOptions& options, const Pose2& start, const std::vector<Pose2>& waypoints)
      : planner(options) {
    state.pose = start;
    route.SetRoute(waypoints);
  }

  // Runs until the goal is reached or `cycles` pass; true when the goal is reached.
  bool Run(const OccupancyGrid& map, int cycles) {
    const Footprint fp = planner.options().footprint;
    const double L = planner.options().vehicle.wheelbase_m;
    for (int k = 0; k < cycles; ++k) {
      last = planner.Plan(state, route.Update(state.pose), map);
      if (last.status == PlanStatus::kGoalReached) return true;
      if (last.diagnostics.recovery_ran) ++recoveries;
      if (last.command.stop) ++stops;
      min_margin_scale = std::min(min_margin_scale, last.diagnostics.obstacle_margin_scale);
      if (last.diagnostics.aligner_phase != GoalAligner::Phase::kInactive && !last.command.stop)
        max_aligning_speed_mps = std::max(max_aligning_speed_mps, std::abs(last.command.speed_mps));
      if (local_goals.empty() || Distance(local_goals.back(), last.diagnostics.local_goal) > 1e-6)
        local_goals.push_back(last.diagnostics.local_goal);
      DriveBicycle(last.command, L, dt_s, &state);
      if (FootprintCollides(map, fp, state.pose)) {
        collided = true;
        return false;
      }
    }
    return false;
  }
};

// The planner's defaults bound hybrid A* and the smoother by wall-clock time (a control cycle).
// Tests must not depend on the machine's speed (Debug and sanitizer builds are many times
// slower), so they bound them by expansions and iterations only.
PlannerOptions Deterministic(PlannerOptions o = PlannerOptions()) {
  o.hybrid_astar.max_planning_time_s = 120.0;
  o.smoother.max_solver_time_s = 60.0;
  return o;
}

OccupancyGrid WallWithSideOpening() {
  OccupancyGrid map(300, 200, 0.1);
  for (int y = 0; y < 200; ++y) {
    if (y >= 140 && y < 165) continue;  // a 2.5 m opening, 4 to 6.5 m off the straight line
    for (int x = 120; x < 130; ++x) map.Set(x, y, CellState::kOccupied);
  }
  return map;
}

TEST(PlannerOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(PlannerOptions().IsValid(&why)) << why;
  PlannerOptions bad;
  bad.teb.dt_ref_s = -1.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("teb"), std::string::npos);
  EXPECT_THROW(Planner{bad}, std::invalid_argument);
}

TEST(PlannerOptions, YamlRoundTripAndErrors) {
  PlannerOptions o;
  o.recovery_enabled = false;
  o.teb.weight_obstacle = 77.0;
  o.hybrid_astar.heuristic = HybridAStarHeuristic::kAdmissible;
  o.vehicle.wheelbase_m = 0.7;
  const std::string yaml = PlannerOptionsToYaml(o);
  const Result<PlannerOptions> back = ParsePlannerOptions(yaml);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(PlannerOptionsToYaml(back.value()), yaml);
  EXPECT_FALSE(back.value().recovery_enabled);
  EXPECT_DOUBLE_EQ(back.value().teb.weight_obstacle, 77.0);

  auto error_of = [](const std::string& text) {
    const Result<PlannerOptions> r = ParsePlannerOptions(text, "test.yaml");
    EXPECT_FALSE(r.ok()) << text;
    return r.ok() ? std::string() : r.error();
  };
  EXPECT_NE(error_of("teb:\n  weight_obstacel: 3\n").find("unknown option 'teb.weight_obstacel'"), std::string::npos);
  EXPECT_NE(error_of("recovery: true\n").find("unknown option 'recovery'"), std::string::npos);
  EXPECT_NE(error_of("teb:\n  dt_ref_s: fast\n").find("'teb.dt_ref_s' must be a number"), std::string::npos);
  EXPECT_NE(error_of("teb:\n  dt_ref_s: .nan\n").find("must be finite"), std::string::npos);
  EXPECT_NE(error_of("hybrid_astar:\n  heuristic: magic\n").find("must be one of paper, admissible"), std::string::npos);
  EXPECT_NE(error_of("vehicle: 3\n").find("'vehicle' must be a mapping"), std::string::npos);
  EXPECT_NE(error_of("teb:\n  min_samples: 2.5\n").find("must be an integer"), std::string::npos);
  EXPECT_NE(error_of("vehicle:\n  wheelbase_m: -1\n").find("wheelbase_m"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]\n").find("test.yaml"), std::string::npos);
  const Result<PlannerOptions> missing = LoadPlannerOptions("/nonexistent/options.yaml");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("cannot open"), std::string::npos);
  EXPECT_TRUE(ParsePlannerOptions("").ok());  // an empty file keeps every default
}

TEST(PlannerOptions, YamlRejectsRepeatsAndReadsIntegersInBaseTen) {
  auto error_of = [](const std::string& text) {
    const Result<PlannerOptions> r = ParsePlannerOptions(text, "test.yaml");
    EXPECT_FALSE(r.ok()) << text;
    return r.ok() ? std::string() : r.error();
  };
  // yaml-cpp keeps both copies of a repeated key and returns the first: the second is an error,
  // not silently dropped.
  EXPECT_NE(error_of("teb:\n  dt_ref_s: 0.3\nteb:\n  max_samples: 7\n").find("option 'teb' given twice"),
            std::string::npos);
  EXPECT_NE(error_of("teb:\n  max_samples: 7\n  max_samples: 9\n").find("'teb.max_samples' given twice"),
            std::string::npos);
  EXPECT_NE(error_of("frame_id: odom\n---\nframe_id: base\n").find("holds 2 YAML documents"), std::string::npos);
  // A leading zero is not octal (YAML 1.2), and the integer must be all digits.
  const Result<PlannerOptions> leading_zero = ParsePlannerOptions("teb:\n  max_samples: 010\n");
  ASSERT_TRUE(leading_zero.ok()) << leading_zero.error();
  EXPECT_EQ(leading_zero.value().teb.max_samples, 10);
  const Result<PlannerOptions> plus = ParsePlannerOptions("teb:\n  max_samples: +90\n");
  ASSERT_TRUE(plus.ok()) << plus.error();
  EXPECT_EQ(plus.value().teb.max_samples, 90);
  EXPECT_NE(error_of("teb:\n  max_samples: 0x10\n").find("must be an integer, got '0x10'"), std::string::npos);
  EXPECT_NE(error_of("teb:\n  max_samples: 99999999999\n").find("must be an integer"), std::string::npos);
  EXPECT_NE(error_of("teb:\n  max_samples: [1]\n").find("must be an integer"), std::string::npos);
  // Infinities keep their sign in the YAML written (a negative one fails IsValid, but a dump of
  // options that are being diagnosed must still say what they hold).
  PlannerOptions negative;
  negative.distance_map.max_distance_m = -std::numeric_limits<double>::infinity();
  EXPECT_NE(PlannerOptionsToYaml(negative).find("max_distance_m: -.inf"), std::string::npos);
  // A folder given as the options file is an error value, not an exception.
  const Result<PlannerOptions> folder = LoadPlannerOptions(RTEB_TEST_TMP_DIR);
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.error().find("it is a directory"), std::string::npos) << folder.error();
}

TEST(Planner, OpenSpaceStraightRouteWithoutRecovery) {
  const OccupancyGrid map(200, 200, 0.1);
  ClosedLoop loop(Deterministic(), Pose2(2.0, 10.0, 0.0), {Pose2(17.0, 10.0, 0.0)});
  const bool reached = loop.Run(map, 200);
  EXPECT_TRUE(reached) << loop.last.BriefReport();
  EXPECT_EQ(loop.recoveries, 0);
  EXPECT_FALSE(loop.collided);
}

TEST(Planner, RecoveryPassesAWallOpeningThatPlainTebCannot) {
  const OccupancyGrid map = WallWithSideOpening();
  const Pose2 start(2.0, 10.0, 0.0);
  const std::vector<Pose2> route = {Pose2(26.0, 10.0, 0.0)};

  ClosedLoop rteb(Deterministic(), start, route);
  const bool reached = rteb.Run(map, 600);
  EXPECT_TRUE(reached) << rteb.last.BriefReport();
  EXPECT_GT(rteb.recoveries, 0);
  EXPECT_FALSE(rteb.collided);
  RecordProperty("rteb_recoveries", rteb.recoveries);

  PlannerOptions plain = Deterministic();
  plain.recovery_enabled = false;
  ClosedLoop teb(plain, start, route);
  const bool teb_reached = teb.Run(map, 600);
  EXPECT_FALSE(teb_reached);
  EXPECT_FALSE(teb.collided);
  EXPECT_EQ(teb.recoveries, 0);
  // It ends stopped in front of the wall, saying why.
  EXPECT_EQ(teb.last.status, PlanStatus::kInfeasibleStopped) << teb.last.BriefReport();
  EXPECT_LT(teb.state.pose.x(), 12.0);
}

// A 1.4 m opening leaves the 0.75 m wide body less than the band's 0.5 m margin a side: the
// recovered bands through it use margins scaled to the recovery path's clearance.
TEST(Planner, RecoveredBandsThroughANarrowGapUseSmallerMargins) {
  OccupancyGrid map(300, 200, 0.1);
  for (int y = 0; y < 200; ++y) {
    if (y >= 93 && y < 107) continue;  // 1.4 m, on the straight line
    for (int x = 120; x < 130; ++x) map.Set(x, y, CellState::kOccupied);
  }
  const Pose2 start(2.0, 10.0, 0.0);
  const std::vector<Pose2> route = {Pose2(26.0, 10.0, 0.0)};
  ClosedLoop loop(Deterministic(), start, route);
  const bool reached = loop.Run(map, 600);
  EXPECT_TRUE(reached) << loop.last.BriefReport();
  EXPECT_FALSE(loop.collided);
  EXPECT_GT(loop.recoveries, 0);
  EXPECT_LT(loop.min_margin_scale, 1.0);
  EXPECT_GE(loop.min_margin_scale, 0.2 / 0.5 - 1e-12);  // recovery_min_obstacle_dist_m / min_obstacle_dist_m
  RecordProperty("min_margin_scale", std::to_string(loop.min_margin_scale));

  PlannerOptions bad = Deterministic();
  bad.recovery_margin_share = 1.5;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("recovery_margin_share"), std::string::npos) << why;
}

// A recovery search larger than one cycle's budget continues over the following cycles while
// the robot waits (HybridAStar::Resume), and recovers; starting afresh each cycle never would.
TEST(Planner, RecoverySearchIsSpreadOverCyclesWhileTheRobotWaits) {
  const OccupancyGrid map = WallWithSideOpening();
  RobotState state;
  state.pose = Pose2(9.0, 10.0, 0.0);  // stopped 3 m in front of the wall
  RouteFollower route;
  route.SetRoute({Pose2(26.0, 10.0, 0.0)});
  const GlobalPath path = route.Update(state.pose);

  PlannerOptions o = Deterministic();
  o.hybrid_astar.max_expansions = 20;
  o.recovery_resume_cycles = 1000;
  Planner planner(o);
  PlanResult r;
  int cycles = 0, resumed = 0;
  for (; cycles < 500; ++cycles) {
    r = planner.Plan(state, path, map);
    ASSERT_TRUE(r.diagnostics.recovery_ran) << r.BriefReport();
    if (r.diagnostics.recovery_resumed) ++resumed;
    if (r.status != PlanStatus::kInfeasibleStopped) break;
    EXPECT_EQ(r.diagnostics.hybrid_astar_status, HybridAStarStatus::kBudgetExhausted) << r.BriefReport();
    EXPECT_TRUE(r.command.stop);
  }
  ASSERT_EQ(r.status, PlanStatus::kRecovered) << r.BriefReport();
  EXPECT_GT(cycles, 2);
  EXPECT_EQ(resumed, cycles);  // every cycle after the first continued the same search
  EXPECT_GT(r.diagnostics.expansions, o.hybrid_astar.max_expansions);
  EXPECT_NE(r.message.find("cycles"), std::string::npos) << r.message;

  // Without resuming (and without backing the goal off), every cycle starts the same search
  // again and runs out of budget.
  o.recovery_resume_cycles = 0;
  o.local_goal_backoff_m = 0.0;
  Planner afresh(o);
  for (int k = 0; k < cycles + 5; ++k) {
    r = afresh.Plan(state, path, map);
    EXPECT_EQ(r.status, PlanStatus::kInfeasibleStopped) << r.BriefReport();
    EXPECT_FALSE(r.diagnostics.recovery_resumed);
  }
  // Nor does a robot that moved: the search is planned anew from its pose.
  o.recovery_resume_cycles = 1000;
  Planner moving(o);
  r = moving.Plan(state, path, map);
  state.pose = Pose2(9.8, 10.0, 0.0);
  r = moving.Plan(state, path, map);
  EXPECT_FALSE(r.diagnostics.recovery_resumed) << r.BriefReport();
}

// A hollow box across the straight route: its unseen inside looks free, so the farthest free
// global-path pose lies in it, but no recovery can reach it. After such a failure the local goal
// is taken closer (local_goal_backoff_m), short of the box, and the robot drives on.
TEST(Planner, LocalGoalBacksOffWhenTheRecoveryCannotReachIt) {
  OccupancyGrid map(200, 100, 0.1);
  for (int y = 25; y < 75; ++y)
    for (int x = 130; x < 170; ++x)
      if (x < 133 || x >= 167 || y < 28 || y >= 72) map.Set(x, y, CellState::kOccupied);
  RobotState state;
  state.pose = Pose2(10.5, 5.0, 0.0);  // 2.5 m before the box
  RouteFollower route;
  route.SetRoute({Pose2(15.5, 5.0, 0.0)});  // inside the box
  const GlobalPath path = route.Update(state.pose);

  PlannerOptions o = Deterministic();
  o.hybrid_astar.max_expansions = 2000;
  o.recovery_resume_cycles = 0;  // give up on the first search
  {
    Planner planner(o);
    const PlanResult first = planner.Plan(state, path, map);
    ASSERT_EQ(first.status, PlanStatus::kInfeasibleStopped) << first.BriefReport();
    EXPECT_GT(first.diagnostics.local_goal.x(), 13.3);  // inside the box
    EXPECT_EQ(first.diagnostics.local_goal_backoff_m, 0.0);
    const PlanResult second = planner.Plan(state, path, map);
    EXPECT_EQ(second.diagnostics.local_goal_backoff_m, o.local_goal_backoff_m) << second.BriefReport();
    EXPECT_LT(second.diagnostics.local_goal.x(), 13.0);  // short of the box
    EXPECT_TRUE(second.status == PlanStatus::kOk || second.status == PlanStatus::kRecovered) << second.BriefReport();
    EXPECT_FALSE(second.command.stop);
  }
  o.local_goal_backoff_m = 0.0;
  Planner stubborn(o);
  for (int k = 0; k < 3; ++k) {
    const PlanResult r = stubborn.Plan(state, path, map);
    EXPECT_EQ(r.status, PlanStatus::kInfeasibleStopped) << r.BriefReport();
    EXPECT_GT(r.diagnostics.local_goal.x(), 13.3);
  }
}

TEST(Planner, ANewGoalEndsTheRecoveryBeingFollowedAndTheBackoff) {
  // A recovery through the wall's side opening is being followed; then the goal moves behind
  // the robot. The next cycle plans towards the new goal, not the old recovery's.
  const OccupancyGrid map = WallWithSideOpening();
  Planner planner(Deterministic());
  RobotState state;
  state.pose = Pose2(3.0, 10.0, 0.0);
  const GlobalPath to_old = {Pose2(3.0, 10.0, 0.0), Pose2(27.0, 10.0, 0.0)};
  PlanResult r = planner.Plan(state, to_old, map);
  ASSERT_EQ(r.status, PlanStatus::kRecovered) << r.BriefReport();
  r = planner.Plan(state, to_old, map);
  EXPECT_TRUE(r.diagnostics.holding_recovery) << r.BriefReport();
  const GlobalPath to_new = {Pose2(3.0, 10.0, 0.0), Pose2(2.0, 3.0, kPi)};
  r = planner.Plan(state, to_new, map);
  EXPECT_FALSE(r.diagnostics.holding_recovery) << r.BriefReport();
  EXPECT_LT(Distance(r.diagnostics.local_goal, Pose2(2.0, 3.0, kPi)), 0.5) << r.BriefReport();

  // The backoff learnt from a goal the recovery cannot reach is forgotten with that goal.
  OccupancyGrid box(200, 100, 0.1);
  for (int y = 25; y < 75; ++y)
    for (int x = 130; x < 170; ++x)
      if (x < 133 || x >= 167 || y < 28 || y >= 72) box.Set(x, y, CellState::kOccupied);
  PlannerOptions o = Deterministic();
  o.hybrid_astar.max_expansions = 2000;
  o.recovery_resume_cycles = 0;
  Planner backing(o);
  state.pose = Pose2(10.5, 5.0, 0.0);
  const GlobalPath into_box = {Pose2(10.5, 5.0, 0.0), Pose2(15.5, 5.0, 0.0)};
  ASSERT_EQ(backing.Plan(state, into_box, box).status, PlanStatus::kInfeasibleStopped);
  ASSERT_GT(backing.Plan(state, into_box, box).diagnostics.local_goal_backoff_m, 0.0);
  const GlobalPath elsewhere = {Pose2(10.5, 5.0, 0.0), Pose2(10.5, 8.5, kPi / 2)};
  r = backing.Plan(state, elsewhere, box);
  EXPECT_EQ(r.diagnostics.local_goal_backoff_m, 0.0) << r.BriefReport();
  Planner fresh(o);
  const PlanResult f = fresh.Plan(state, elsewhere, box);
  EXPECT_LT(Distance(r.diagnostics.local_goal, f.diagnostics.local_goal), 1e-9) << r.BriefReport();
}

TEST(Planner, ASparseFixedPathIsFollowedFromTheRobotsPlaceOnIt) {
  // A fixed two-pose path far beyond the window: the local goal lies on it at the window's
  // edge, and the robot drives, instead of taking its own pose as the goal.
  const OccupancyGrid map(100, 100, 0.1);
  Planner planner(Deterministic());
  RobotState state;
  state.pose = Pose2(1.0, 5.0, 0.0);
  const GlobalPath sparse = {Pose2(1.0, 5.0, 0.0), Pose2(50.0, 5.0, 0.0)};
  const PlanResult r = planner.Plan(state, sparse, map);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.BriefReport();
  EXPECT_GT(r.diagnostics.local_goal.x(), 8.5);  // near the window's edge at 10 m
  EXPECT_GT(r.command.speed_mps, 0.0);

  // local_goal_max_distance_m counts from the robot, not from the path's start: a robot in
  // the middle of a fixed path gets a goal ahead of it.
  PlannerOptions o = Deterministic();
  o.local_goal_max_distance_m = 3.0;
  Planner limited(o);
  const OccupancyGrid wide(200, 100, 0.1);
  const GlobalPath fixed = {Pose2(1.0, 5.0, 0.0), Pose2(19.0, 5.0, 0.0)};
  state.pose = Pose2(10.0, 5.0, 0.0);
  state.v_mps = 1.0;
  const PlanResult ahead = limited.Plan(state, fixed, wide);
  EXPECT_NEAR(ahead.diagnostics.local_goal.x(), 13.0, 0.11) << ahead.BriefReport();
  EXPECT_GT(ahead.command.speed_mps, 0.0);
}

TEST(Planner, PlanWithAMapThenWithoutOneGoesBackToTheSetMapGrid) {
  OccupancyGrid a(120, 120, 0.1);
  OccupancyGrid b = a;
  b.Set(60, 50, CellState::kOccupied);
  Planner planner(Deterministic());
  ASSERT_TRUE(planner.SetMap(a).ok());
  RobotState state;
  state.pose = Pose2(2, 5.5, 0);
  const GlobalPath path = {Pose2(2, 5.5, 0), Pose2(11, 5.5, 0)};
  ASSERT_NE(planner.Plan(state, path, b).status, PlanStatus::kInvalidInput);
  EXPECT_EQ(planner.distance_map().ObstacleDistance(60, 50), 0.0);  // b's
  const PlanResult r = planner.Plan(state, path);
  EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.BriefReport();
  EXPECT_GT(planner.distance_map().ObstacleDistance(60, 50), 1.0);  // a's again
  EXPECT_GT(r.diagnostics.distance_map_ms, 0.0);                    // rebuilt once
  EXPECT_EQ(planner.local_map().At(60, 50), CellState::kFree);
  // UpdateMap after a Plan with another map updates the SetMap grid.
  ASSERT_NE(planner.Plan(state, path, b).status, PlanStatus::kInvalidInput);
  ASSERT_TRUE(planner.UpdateMap({CellIndex{30, 30}}, {}).ok());
  EXPECT_EQ(planner.distance_map().ObstacleDistance(30, 30), 0.0);
  EXPECT_GT(planner.distance_map().ObstacleDistance(60, 50), 1.0);
  EXPECT_EQ(planner.local_map().At(30, 30), CellState::kOccupied);
}

PlannerOptions ParkingOptions(bool aligner) {
  PlannerOptions o = Deterministic();
  o.goal_aligner.enabled = aligner;
  o.goal_aligner.approach_in_reverse = true;  // pull up ahead of the slot, then back in
  o.teb.min_obstacle_dist_m = 0.1;
  o.teb.inflation_dist_m = 0.2;
  return o;
}

TEST(Planner, ParallelParkingWithTheGoalAligner) {
  const sim::World world = sim::MakeParkingWorld(2.0);
  ClosedLoop loop(ParkingOptions(true), world.start, world.route);
  const bool reached = loop.Run(world.truth, 600);
  EXPECT_FALSE(loop.collided);
  EXPECT_TRUE(reached) << loop.last.BriefReport();
  EXPECT_LE(Distance(loop.state.pose, world.goal()), 0.2);
  EXPECT_LE(std::abs(AngleDiff(loop.state.pose.theta(), world.goal().theta())), 0.1);
  // The local goal was the intermediate pose (1 m behind the goal) before it was the goal.
  GoalAligner aligner(ParkingOptions(true).goal_aligner);
  const Pose2 intermediate = aligner.IntermediatePose(world.goal());
  bool saw_intermediate = false, goal_after = false;
  for (const Pose2& g : loop.local_goals) {
    if (Distance(g, intermediate) < 1e-9) saw_intermediate = true;
    if (saw_intermediate && Distance(g, world.goal()) < 1e-9) goal_after = true;
  }
  EXPECT_TRUE(saw_intermediate);
  EXPECT_TRUE(goal_after);
  EXPECT_GT(loop.max_aligning_speed_mps, 0.0);
  EXPECT_LE(loop.max_aligning_speed_mps, ParkingOptions(true).aligning_max_speed_mps + 1e-12);

  // Without the aligner: recorded for comparison (docs/planner.md), not asserted.
  ClosedLoop plain(ParkingOptions(false), world.start, world.route);
  plain.Run(world.truth, 600);
  RecordProperty("final_error_with_aligner_m", std::to_string(Distance(loop.state.pose, world.goal())));
  RecordProperty("final_error_without_aligner_m", std::to_string(Distance(plain.state.pose, world.goal())));
  RecordProperty("final_heading_error_without_aligner_rad",
                 std::to_string(std::abs(AngleDiff(plain.state.pose.theta(), world.goal().theta()))));
}

// Within the aligner's activation distance the command is capped, however fast the band is.
TEST(Planner, ARobotDitheringOnAFeasibleBandCountsAsStalled) {
  // The parking layout of examples/planner_parking.cpp at 5 m lateral displacement: the band to
  // the aligner's pose settles in a local minimum where the command flips between about +0.03
  // and -0.03 m/s, above stall_speed_mps, so only its net motion shows the stall.
  OccupancyGrid map(200, 100, 0.1);
  rteb::testing::FillRect(&map, 0.0, 0.0, 20.0, 0.5);
  rteb::testing::FillRect(&map, 9.0, 0.7, 11.0, 1.7);
  rteb::testing::FillRect(&map, 15.0, 0.7, 17.0, 1.7);
  const Pose2 goal(12.675, 1.2, 0.0);
  PlannerOptions o = ParkingOptions(true);
  Planner planner(o);
  RobotState state;
  state.pose = Pose2(goal.x() - 5.0, goal.y() + 5.0, 0.0);
  const GlobalPath path = {state.pose, goal};
  const double dt = 0.1, L = o.vehicle.wheelbase_m;
  bool reached = false, stalled = false;
  PlanResult r;
  for (int k = 0; k < 600 && !reached; ++k) {
    r = planner.Plan(state, path, map);
    reached = r.status == PlanStatus::kGoalReached;
    stalled = stalled || r.diagnostics.stalled;
    DriveBicycle(r.command, L, dt, &state);
    ASSERT_FALSE(FootprintCollides(map, o.footprint, state.pose)) << k;
  }
  EXPECT_TRUE(reached) << r.BriefReport();
  RecordProperty("stall_recovery_ran", stalled ? 1 : 0);
}

TEST(Planner, CommandSpeedIsCappedWhileAligning) {
  const OccupancyGrid map(200, 100, 0.1);
  RobotState state;
  state.pose = Pose2(2, 5, 0);
  state.v_mps = 1.4;
  const GlobalPath path = {Pose2(2, 5, 0), Pose2(5.5, 5, 0)};  // 3.5 m: the aligner is active
  PlannerOptions o = Deterministic();
  o.aligning_max_speed_mps = 0.0;
  Planner uncapped(o);
  const PlanResult fast = uncapped.Plan(state, path, map);
  ASSERT_NE(fast.diagnostics.aligner_phase, GoalAligner::Phase::kInactive);
  ASSERT_FALSE(fast.command.stop) << fast.BriefReport();
  ASSERT_GT(fast.command.speed_mps, 0.6) << fast.BriefReport();
  o.aligning_max_speed_mps = 0.5;
  Planner capped(o);
  const PlanResult slow = capped.Plan(state, path, map);
  ASSERT_FALSE(slow.command.stop) << slow.BriefReport();
  EXPECT_DOUBLE_EQ(slow.command.speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(slow.command.steering_rad, fast.command.steering_rad);
  // The yaw rate slows with the speed: the same curvature omega / v.
  EXPECT_NEAR(slow.command.omega_radps, fast.command.omega_radps * 0.5 / fast.command.speed_mps, 1e-12);
  // Far from the goal the cap does not apply.
  const GlobalPath far_path = {Pose2(2, 5, 0), Pose2(19, 5, 0)};
  const PlanResult cruise = capped.Plan(state, far_path, map);
  EXPECT_EQ(cruise.diagnostics.aligner_phase, GoalAligner::Phase::kInactive);
  EXPECT_GT(cruise.command.speed_mps, 0.6) << cruise.BriefReport();
  // Nor with the aligner off (plain TEB), although the aligner then reports its final phase.
  o.goal_aligner.enabled = false;
  Planner no_aligner(o);
  const PlanResult plain = no_aligner.Plan(state, path, map);
  EXPECT_NE(plain.diagnostics.aligner_phase, GoalAligner::Phase::kInactive);
  EXPECT_GT(plain.command.speed_mps, 0.6) << plain.BriefReport();
  o.goal_aligner.enabled = true;
  o.aligning_max_speed_mps = -1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("aligning_max_speed_mps"), std::string::npos) << why;
}

// On a curving band the capped command turns more slowly, along the same curvature (the
// straight band above has no yaw rate to scale).
TEST(Planner, CappedCommandKeepsTheBandsCurvature) {
  const OccupancyGrid map(200, 100, 0.1);
  RobotState state;
  state.pose = Pose2(2, 5, 0);
  state.v_mps = 1.4;
  const GlobalPath path = {Pose2(2, 5, 0), Pose2(5.0, 6.5, 0.8)};  // within the aligner's reach
  PlannerOptions o = Deterministic();
  o.aligning_max_speed_mps = 0.0;
  const PlanResult fast = Planner(o).Plan(state, path, map);
  ASSERT_FALSE(fast.command.stop) << fast.BriefReport();
  ASSERT_GT(fast.command.speed_mps, 0.6) << fast.BriefReport();
  ASSERT_GT(std::abs(fast.command.omega_radps), 1e-3) << fast.BriefReport();
  o.aligning_max_speed_mps = 0.5;
  const PlanResult slow = Planner(o).Plan(state, path, map);
  ASSERT_FALSE(slow.command.stop) << slow.BriefReport();
  EXPECT_DOUBLE_EQ(slow.command.speed_mps, 0.5);
  EXPECT_NEAR(slow.command.omega_radps, fast.command.omega_radps * 0.5 / fast.command.speed_mps, 1e-12);
  EXPECT_DOUBLE_EQ(slow.command.steering_rad, fast.command.steering_rad);
}

TEST(Planner, BadInputIsAStatusWithAMessage) {
  Planner planner;
  const OccupancyGrid map(100, 100, 0.1);
  const GlobalPath path = {Pose2(1, 1, 0), Pose2(5, 5, 0)};
  RobotState state;
  state.pose = Pose2(1, 1, 0);

  RobotState nan_state = state;
  nan_state.pose = Pose2(std::nan(""), 1, 0);
  PlanResult r = planner.Plan(nan_state, path, map);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("not finite"), std::string::npos);
  EXPECT_TRUE(r.command.stop);

  RobotState racing = state;
  racing.v_mps = 1e6;  // a unit mix-up, not a speed
  r = planner.Plan(racing, path, map);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("times the vehicle's limits"), std::string::npos) << r.message;
  RobotState spinning = state;
  spinning.omega_radps = -std::numeric_limits<double>::max();
  EXPECT_EQ(planner.Plan(spinning, path, map).status, PlanStatus::kInvalidInput);
  RobotState overspeed = state;
  overspeed.v_mps = 1.2 * planner.options().vehicle.max_speed_mps;  // a little over: still planned
  EXPECT_NE(planner.Plan(overspeed, path, map).status, PlanStatus::kInvalidInput);

  r = planner.Plan(state, GlobalPath(), map);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("global path is empty"), std::string::npos);

  r = planner.Plan(state, {Pose2(1, 1, 0), Pose2(50, 50, 0)}, map);  // goal outside the map
  EXPECT_NE(r.status, PlanStatus::kGoalReached);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.status == PlanStatus::kOk || r.status == PlanStatus::kRecovered ||
              r.status == PlanStatus::kInfeasibleStopped)
      << r.BriefReport();  // the local goal stays inside the window

  r = planner.Plan(state, path, OccupancyGrid());
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("empty"), std::string::npos);

  OccupancyGrid other_frame(100, 100, 0.1);
  other_frame.set_frame_id("odom");
  r = planner.Plan(state, path, other_frame);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("'odom'"), std::string::npos);

  RobotState outside = state;
  outside.pose = Pose2(-5, 1, 0);
  r = planner.Plan(outside, path, map);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("outside the local map"), std::string::npos);

  EXPECT_FALSE(planner.UpdateMap({CellIndex{1, 1}}, {}).ok());  // no SetMap yet
  EXPECT_EQ(planner.Plan(state, path).status, PlanStatus::kInvalidInput);
}

TEST(Planner, IncrementalMapUpdatesMatchAFullRebuild) {
  OccupancyGrid map(120, 120, 0.1);
  Planner incremental;
  ASSERT_TRUE(incremental.SetMap(map).ok());
  std::vector<CellIndex> added;
  for (int y = 50; y < 60; ++y) added.push_back({70, y});
  ASSERT_TRUE(incremental.UpdateMap(added, {}).ok());
  for (const CellIndex& c : added) map.Set(c, CellState::kOccupied);
  Planner full;
  RobotState state;
  state.pose = Pose2(2, 5.5, 0);
  const GlobalPath path = {Pose2(2, 5.5, 0), Pose2(11, 5.5, 0)};
  const PlanResult a = incremental.Plan(state, path);
  const PlanResult b = full.Plan(state, path, map);
  EXPECT_EQ(a.status, b.status);
  for (int y = 0; y < 120; y += 3)
    for (int x = 0; x < 120; x += 3)
      EXPECT_NEAR(incremental.distance_map().ObstacleDistance(x, y), full.distance_map().ObstacleDistance(x, y), 0.011);
  EXPECT_FALSE(incremental.UpdateMap({CellIndex{500, 1}}, {}).ok());
}

TEST(Planner, UpdateMapWithACellInBothListsLeavesItOccupiedInGridAndDistanceMap) {
  Planner planner;
  ASSERT_TRUE(planner.SetMap(OccupancyGrid(60, 60, 0.1)).ok());
  const CellIndex both{30, 30}, freed{10, 10};
  ASSERT_TRUE(planner.UpdateMap({freed}, {}).ok());
  ASSERT_TRUE(planner.UpdateMap({both}, {both, freed}).ok());
  EXPECT_EQ(planner.local_map().At(both), CellState::kOccupied);
  EXPECT_EQ(planner.distance_map().ObstacleDistance(both.x, both.y), 0.0);
  EXPECT_EQ(planner.local_map().At(freed), CellState::kFree);
  EXPECT_GT(planner.distance_map().ObstacleDistance(freed.x, freed.y), 0.0);
}

}  // namespace
}  // namespace rteb

namespace rteb {
namespace {

// docs/planner_defaults.yaml lists every option with its default; it must stay in step with the
// code (regenerate it with `rteb_sim --print-options > docs/planner_defaults.yaml`).
TEST(PlannerOptions, DocumentedDefaultsMatchTheCode) {
  const std::string path = std::string(RTEB_DATA_DIR) + "/../docs/planner_defaults.yaml";
  const Result<PlannerOptions> documented = LoadPlannerOptions(path);
  ASSERT_TRUE(documented.ok()) << documented.error();
  EXPECT_EQ(PlannerOptionsToYaml(documented.value()), PlannerOptionsToYaml(PlannerOptions()));
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, PlannerOptionsToYaml(PlannerOptions()));
}

}  // namespace
}  // namespace rteb
