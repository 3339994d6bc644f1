#include "rteb/hybrid_astar/hybrid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/core/collision.hpp"
#include "rteb/hybrid_astar/arc.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "support/scenario_worlds.hpp"

namespace rteb {
namespace {

using testing::Scenario;
using testing::Vehicle;

struct Planned {
  HybridAStarResult result;
  HybridAStar::Options options;
};

// A distance map and checker built from the scenario's grid.
struct World {
  explicit World(const Scenario& s) : scenario(s) {
    const Status st = map.Build(s.grid);
    EXPECT_TRUE(st.ok()) << st.message();
    checker = std::make_unique<CircleFootprintChecker>(map, s.vehicle.footprint, CircleFootprintChecker::Options());
  }
  Scenario scenario;
  DistanceMap map;
  std::unique_ptr<CircleFootprintChecker> checker;
};

Planned PlanIn(const World& w, HybridAStar::Options options = HybridAStar::Options()) {
  // These tests check what the search finds, not how fast: a wall-clock budget would make them
  // depend on the machine's load (Debug and sanitizer builds run many times slower). The
  // expansion budget still bounds them; the budget tests set their own limits.
  if (options.max_planning_time_s == HybridAStar::Options().max_planning_time_s) options.max_planning_time_s = 120.0;
  HybridAStar planner(w.scenario.vehicle.model, options);
  return {planner.Plan(w.scenario.start, w.scenario.goal, *w.checker), options};
}

// Every property a found path must have.
void ExpectGoodPath(const World& w, const Planned& p) {
  const Scenario& s = w.scenario;
  const HybridAStarResult& r = p.result;
  ASSERT_EQ(r.status, HybridAStarStatus::kFound) << s.name << " / " << s.vehicle.name << ": " << r.BriefReport();
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.poses.front().pose, s.start) << "the path must start exactly at the start";
  const Pose2& last = r.path.poses.back().pose;
  EXPECT_LE(Distance(last, s.goal), p.options.goal_position_tolerance_m + 1e-9);
  EXPECT_LE(std::abs(AngleDiff(last.theta(), s.goal.theta())), p.options.goal_heading_tolerance_rad + 1e-9);
  if (r.statistics.goal_by_analytic_shot) {
    EXPECT_LT(Distance(last, s.goal), 1e-6);
  }
  const double kappa_max = s.vehicle.model.MaxCurvature();
  double length = 0.0;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const PathPose& pp = r.path.poses[i];
    EXPECT_FALSE(FootprintCollides(s.grid, s.vehicle.footprint, pp.pose))
        << s.name << " / " << s.vehicle.name << ": pose " << i << " " << pp.pose << " collides";
    if (i == 0) continue;
    const PathPose& prev = r.path.poses[i - 1];
    const double chord = Distance(prev.pose, pp.pose);
    EXPECT_LE(chord, p.options.path_spacing_m + 1e-9);
    // Consecutive poses lie on one arc of curvature <= kappa_max driven in prev's direction:
    // the arc through both with prev's heading reproduces pp's heading.
    const double dtheta = AngleDiff(pp.pose.theta(), prev.pose.theta());
    const Eigen::Vector2d local = prev.pose.InverseTransform(pp.pose.position());
    const double sign = static_cast<int>(prev.direction);
    ASSERT_GT(sign * local.x(), 0.0) << "pose " << i << " is not reached driving " << ToString(prev.direction);
    // On an arc the chord's direction is the mean heading: atan2(ly, lx) = dtheta / 2.
    EXPECT_NEAR(std::atan2(local.y() * sign, local.x() * sign), dtheta / 2.0, 1e-6) << "pose " << i;
    const double s_len = std::abs(dtheta) < 1e-12 ? chord : chord * (dtheta / 2.0) / std::sin(dtheta / 2.0);
    EXPECT_LE(std::abs(dtheta) / s_len, kappa_max * (1.0 + 1e-6) + 1e-9) << "pose " << i;
    length += std::abs(s_len);
  }
  EXPECT_NEAR(length, r.statistics.path_length_m, 1e-6 * std::max(1.0, length));
  EXPECT_EQ(static_cast<int>(r.path.Cusps().size()), r.statistics.direction_changes);
  EXPECT_GT(r.statistics.planning_time_s, 0.0);
  EXPECT_GT(r.statistics.collision_checks, 0);
}

bool HasReverse(const Path& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (path.poses[i].direction == Direction::kReverse) return true;
  return false;
}

std::vector<Vehicle> Vehicles() { return {testing::Hunter2Vehicle(), testing::SmallRobot()}; }

TEST(HybridAStarOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(HybridAStar::Options().IsValid(&why)) << why;
  EXPECT_TRUE(CircleFootprintChecker::Options().IsValid(&why)) << why;
}

TEST(HybridAStarOptions, DefaultsAreThePapers) {
  const HybridAStar::Options o;
  EXPECT_EQ(o.steering_resolution, 0.3);
  EXPECT_EQ(o.arc_resolution, 0.5);
  EXPECT_EQ(o.max_arc_length_m, 1.0);
  EXPECT_EQ(o.forward_weight, 1.0);
  EXPECT_EQ(o.backward_weight, 1.0);
  EXPECT_EQ(o.steering_weight, 0.5);
  EXPECT_EQ(o.steering_change_weight, 0.01);
  EXPECT_EQ(o.heuristic_weight, 5.0);
  EXPECT_EQ(o.tie_breaking, 1.0001);
  EXPECT_EQ(o.gear_switch_penalty, 0.0);
  EXPECT_EQ(o.heading_bins, 72);
  EXPECT_EQ(o.heuristic, HybridAStarHeuristic::kPaper);
}

TEST(HybridAStarOptions, IsValidNamesTheBrokenField) {
  struct Case {
    const char* field;
    void (*breaks)(HybridAStar::Options*);
  };
  const Case cases[] = {
      {"steering_resolution", [](HybridAStar::Options* o) { o->steering_resolution = 0.0; }},
      {"arc_resolution", [](HybridAStar::Options* o) { o->arc_resolution = 1.5; }},
      {"max_arc_length_m", [](HybridAStar::Options* o) { o->max_arc_length_m = std::nan(""); }},
      {"forward_weight", [](HybridAStar::Options* o) { o->forward_weight = 0.0; }},
      {"backward_weight", [](HybridAStar::Options* o) { o->backward_weight = -1.0; }},
      {"steering_weight", [](HybridAStar::Options* o) { o->steering_weight = -0.1; }},
      {"steering_change_weight", [](HybridAStar::Options* o) { o->steering_change_weight = INFINITY; }},
      {"gear_switch_penalty", [](HybridAStar::Options* o) { o->gear_switch_penalty = -1.0; }},
      {"heuristic_weight", [](HybridAStar::Options* o) { o->heuristic_weight = 0.0; }},
      {"tie_breaking", [](HybridAStar::Options* o) { o->tie_breaking = 0.99; }},
      {"heuristic_cell_m", [](HybridAStar::Options* o) { o->heuristic_cell_m = -0.2; }},
      {"xy_bin_m", [](HybridAStar::Options* o) { o->xy_bin_m = -0.5; }},
      {"heading_bins", [](HybridAStar::Options* o) { o->heading_bins = 2; }},
      {"collision_step_m", [](HybridAStar::Options* o) { o->collision_step_m = 0.0; }},
      {"goal_position_tolerance_m", [](HybridAStar::Options* o) { o->goal_position_tolerance_m = 0.0; }},
      {"goal_heading_tolerance_rad", [](HybridAStar::Options* o) { o->goal_heading_tolerance_rad = -1.0; }},
      {"analytic_shot_interval", [](HybridAStar::Options* o) { o->analytic_shot_interval = -1; }},
      {"max_expansions", [](HybridAStar::Options* o) { o->max_expansions = 0; }},
      {"max_planning_time_s", [](HybridAStar::Options* o) { o->max_planning_time_s = 0.0; }},
      {"path_spacing_m", [](HybridAStar::Options* o) { o->path_spacing_m = 0.0; }},
  };
  for (const Case& c : cases) {
    HybridAStar::Options o;
    c.breaks(&o);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << c.field;
    EXPECT_NE(why.find(c.field), std::string::npos) << why;
    EXPECT_THROW(HybridAStar(AckermannModel::Hunter2(), o), std::invalid_argument) << c.field;
  }
  CircleFootprintChecker::Options co;
  co.safety_margin_m = -1.0;
  std::string why;
  EXPECT_FALSE(co.IsValid(&why));
  EXPECT_NE(why.find("safety_margin_m"), std::string::npos);
}

// xy_bin_m = 0 scales the bin with the vehicle (half the larger of the wheelbase and s_max); a
// positive value is taken as given; either is rounded to whole map cells.
TEST(HybridAStarOptions, XyBinScalesWithTheVehicleUnlessGiven) {
  const HybridAStar hunter(AckermannModel::Hunter2());  // wheelbase 0.65 m < s_max = 1 m
  EXPECT_DOUBLE_EQ(hunter.XyBinFor(0.1), 0.5);
  EXPECT_DOUBLE_EQ(hunter.XyBinFor(0.2), 0.6);  // 2.5 cells round to 3
  EXPECT_DOUBLE_EQ(hunter.XyBinFor(1.0), 1.0);  // never less than a cell
  AckermannModel car = AckermannModel::Hunter2();
  car.wheelbase_m = 2.0;
  EXPECT_DOUBLE_EQ(HybridAStar(car).XyBinFor(0.1), 1.0);
  HybridAStar::Options long_arcs;
  long_arcs.max_arc_length_m = 3.0;
  EXPECT_DOUBLE_EQ(HybridAStar(car, long_arcs).XyBinFor(0.1), 1.5);
  HybridAStar::Options given;
  given.xy_bin_m = 0.3;
  EXPECT_DOUBLE_EQ(HybridAStar(car, given).XyBinFor(0.1), 0.3);
  EXPECT_DOUBLE_EQ(HybridAStar(car, given).XyBinFor(0.25), 0.25);
}

// The bin a search uses is the one XyBinFor names: the same search with that edge given
// explicitly expands exactly the same nodes.
TEST(HybridAStarOptions, ScaledBinIsTheSearchesBin) {
  const testing::Scenario s = testing::ScenarioByName("wall_gap");
  DistanceMap map;
  ASSERT_TRUE(map.Build(s.grid).ok());
  const CircleFootprintChecker checker(map, s.vehicle.footprint, CircleFootprintChecker::Options());
  AckermannModel big = s.vehicle.model;
  big.wheelbase_m = 1.6;  // 0.8 m bins, not the small robot's 0.5 m
  HybridAStar scaled(big);
  ASSERT_DOUBLE_EQ(scaled.XyBinFor(s.grid.resolution()), 0.8);
  HybridAStar::Options given;
  given.xy_bin_m = 0.8;
  HybridAStar explicit_bins(big, given);
  HybridAStar::Options half;
  half.xy_bin_m = 0.5;
  HybridAStar half_bins(big, half);
  const HybridAStarResult a = scaled.Plan(s.start, s.goal, checker);
  const HybridAStarResult b = explicit_bins.Plan(s.start, s.goal, checker);
  const HybridAStarResult c = half_bins.Plan(s.start, s.goal, checker);
  EXPECT_EQ(a.statistics.expansions, b.statistics.expansions);
  EXPECT_EQ(a.statistics.nodes_generated, b.statistics.nodes_generated);
  EXPECT_EQ(a.statistics.path_length_m, b.statistics.path_length_m);
  EXPECT_NE(a.statistics.nodes_generated, c.statistics.nodes_generated);
}

TEST(HybridAStarOptions, RejectsInvalidModel) {
  AckermannModel m = AckermannModel::Hunter2();
  m.wheelbase_m = -1.0;
  EXPECT_THROW(HybridAStar(m, HybridAStar::Options()), std::invalid_argument);
}

TEST(HybridAStarStatus, EveryStatusHasADistinctName) {
  const HybridAStarStatus all[] = {HybridAStarStatus::kFound,          HybridAStarStatus::kStartInCollision,
                                   HybridAStarStatus::kGoalInCollision, HybridAStarStatus::kStartOutsideMap,
                                   HybridAStarStatus::kGoalOutsideMap,  HybridAStarStatus::kNoPath,
                                   HybridAStarStatus::kBudgetExhausted, HybridAStarStatus::kCancelled,
                                   HybridAStarStatus::kInvalidInput};
  std::set<std::string> names;
  for (HybridAStarStatus s : all) names.insert(ToString(s));
  EXPECT_EQ(names.size(), 9u);
  EXPECT_STREQ(ToString(HybridAStarHeuristic::kPaper), "paper");
  EXPECT_STREQ(ToString(HybridAStarHeuristic::kAdmissible), "admissible");
  EXPECT_STREQ(ToString(HybridAStarHeuristic::kObstacleAware), "obstacle_aware");
  const HybridAStarResult unrun;
  EXPECT_FALSE(unrun.IsSolutionUsable());
  EXPECT_FALSE(unrun.message.empty());
}

TEST(HybridAStarScenarios, EveryTwentyMetreScenarioIsSolvedWithThePapersHeuristic) {
  for (const Vehicle& v : Vehicles()) {
    for (const std::string& name : testing::TwentyMetreScenarioNames()) {
      SCOPED_TRACE(name + " / " + v.name);
      const World w(testing::ScenarioByName(name, v));
      ExpectGoodPath(w, PlanIn(w));
    }
  }
}

TEST(HybridAStarScenarios, EveryTwentyMetreScenarioIsSolvedWithTheAdmissibleHeuristic) {
  HybridAStar::Options o;
  o.heuristic = HybridAStarHeuristic::kAdmissible;
  for (const std::string& name : testing::TwentyMetreScenarioNames()) {
    SCOPED_TRACE(name);
    const World w(testing::ScenarioByName(name));
    ExpectGoodPath(w, PlanIn(w, o));
  }
}

TEST(HybridAStarScenarios, EveryTwentyMetreScenarioIsSolvedWithTheObstacleAwareHeuristic) {
  HybridAStar::Options o;
  o.heuristic = HybridAStarHeuristic::kObstacleAware;
  for (const Vehicle& v : Vehicles()) {
    for (const std::string& name : testing::TwentyMetreScenarioNames()) {
      SCOPED_TRACE(name + " / " + v.name);
      const World w(testing::ScenarioByName(name, v));
      ExpectGoodPath(w, PlanIn(w, o));
    }
  }
}

// The paper's Euclidean heuristic fills the bins in front of wall50's wall (174 k expansions);
// the obstacle-aware distance leads the search to the opening.
TEST(HybridAStarScenarios, ObstacleAwareHeuristicGoesRoundTheWall) {
  const World w(testing::Wall50());
  HybridAStar::Options o;
  o.heuristic = HybridAStarHeuristic::kObstacleAware;
  o.max_expansions = 5000;
  const Planned p = PlanIn(w, o);
  ExpectGoodPath(w, p);
  EXPECT_LT(p.result.statistics.expansions, 2000) << p.result.BriefReport();
}

// The 50 m worlds' car (2 m wheelbase) searches over 1 m bins by default. The paper's heuristic
// then still gets through wall50's opening and through narrower ones, 2.4 m for the 2 m wide
// body, low and high in the wall.
TEST(HybridAStarScenarios, TheLargeCarsDefaultBinsGetThroughNarrowOpenings) {
  ASSERT_DOUBLE_EQ(HybridAStar(testing::LargeCar().model).XyBinFor(0.1), 1.0);
  std::vector<Scenario> worlds = {testing::Wall50()};
  for (const double opening_y : {20.0, 40.0}) {
    Scenario s = testing::Open50();
    s.name = "wall50, a 2.4 m opening from y = " + std::to_string(opening_y);
    testing::FillRect(&s.grid, 24.5, 0.0, 25.5, opening_y);
    testing::FillRect(&s.grid, 24.5, opening_y + 2.4, 25.5, 50.0);
    worlds.push_back(s);
  }
  for (const Scenario& s : worlds) {
    SCOPED_TRACE(s.name);
    const World w(s);
    const Planned p = PlanIn(w);
    ExpectGoodPath(w, p);  // (its exact footprint checks allow no way but the opening)
  }
}

TEST(HybridAStarScenarios, WithoutShotsTheGoalToleranceEndsTheSearch) {
  // The paper's heuristic ignores the heading, so without Reeds-Shepp shots the goal test needs
  // a tolerance of the order of the bins (0.5 m, 5 degrees) and the primitives' heading steps.
  HybridAStar::Options o;
  o.analytic_shot_interval = 0;
  o.goal_position_tolerance_m = 0.3;
  o.goal_heading_tolerance_rad = 0.2;
  const World w(testing::Open());
  const Planned p = PlanIn(w, o);
  ExpectGoodPath(w, p);
  EXPECT_FALSE(p.result.statistics.goal_by_analytic_shot);
  EXPECT_EQ(p.result.statistics.analytic_shots, 0);
}

TEST(HybridAStarScenarios, ParallelParkingReversesForEveryLateralDisplacement) {
  for (const Vehicle& v : Vehicles()) {
    for (double lateral = 2.0; lateral <= 4.0 + 1e-9; lateral += 0.5) {
      SCOPED_TRACE(v.name + " lateral " + std::to_string(lateral));
      const World w(testing::ParallelPark(lateral, v));
      const Planned p = PlanIn(w);
      ExpectGoodPath(w, p);
      EXPECT_TRUE(HasReverse(p.result.path));
    }
  }
}

TEST(HybridAStarScenarios, UTurnReverses) {
  for (const Vehicle& v : Vehicles()) {
    SCOPED_TRACE(v.name);
    const World w(testing::UTurn(v));
    const Planned p = PlanIn(w);
    ExpectGoodPath(w, p);
    EXPECT_TRUE(HasReverse(p.result.path));
    EXPECT_GE(p.result.statistics.direction_changes, 1);
  }
}

TEST(HybridAStarScenarios, PrimitivesTurningHalfATurnOrMoreAreWrapped) {
  // Long primitives on a tight turn: heading changes of up to 2 s_max kappa_max = 5.5 rad, past
  // the child kernel's one-turn wrap, so the search wraps and bins those children itself.
  HybridAStar::Options o;
  // (Debug builds also assert that every binned heading lies in [-pi, pi].)
  o.max_arc_length_m = 2.0;
  const World w(testing::WallGap(testing::SmallRobot()));
  ASSERT_GE(2.0 * o.max_arc_length_m * w.scenario.vehicle.model.MaxCurvature(), kPi);
  const Planned p = PlanIn(w, o);
  ExpectGoodPath(w, p);
  EXPECT_GT(p.result.statistics.expansions, 0);
}

TEST(HybridAStarScenarios, ResultsAreDeterministic) {
  for (const std::string& name : testing::TwentyMetreScenarioNames()) {
    const World w(testing::ScenarioByName(name));
    HybridAStar planner(w.scenario.vehicle.model, HybridAStar::Options());
    const HybridAStarResult a = planner.Plan(w.scenario.start, w.scenario.goal, *w.checker);
    const HybridAStarResult b = planner.Plan(w.scenario.start, w.scenario.goal, *w.checker);  // reused buffers
    const Planned c = PlanIn(w);                                                             // a new planner
    ASSERT_EQ(a.status, HybridAStarStatus::kFound) << name;
    for (const HybridAStarResult* other : {&b, &c.result}) {
      ASSERT_EQ(other->path.size(), a.path.size()) << name;
      for (std::size_t i = 0; i < a.path.size(); ++i) {
        EXPECT_EQ(other->path.poses[i].pose, a.path.poses[i].pose) << name << " pose " << i;
        EXPECT_EQ(other->path.poses[i].direction, a.path.poses[i].direction);
      }
      EXPECT_EQ(other->statistics.expansions, a.statistics.expansions);
    }
  }
}

// `s` with its map (and start and goal) carried by `to`: the same world elsewhere in the plane.
Scenario Moved(const Scenario& s, const Pose2& to) {
  Scenario m = s;
  m.grid = OccupancyGrid(s.grid.width(), s.grid.height(), s.grid.resolution(), to * s.grid.origin());
  for (int y = 0; y < s.grid.height(); ++y)
    for (int x = 0; x < s.grid.width(); ++x) m.grid.Set(x, y, s.grid.At(x, y));
  m.start = to * s.start;
  m.goal = to * s.goal;
  return m;
}

// One planner used on maps of other sizes and places in turn (its bin index moves, shrinks and
// grows between the calls, with negative and rotated origins) finds exactly what a new planner
// finds on each.
TEST(HybridAStarScenarios, AReusedPlannerMatchesANewOneOnEveryMap) {
  const Scenario narrow = testing::NarrowGap();
  std::vector<Scenario> worlds = {narrow, Moved(narrow, Pose2(-37.3, -12.1, 0.0)), testing::Open50(),
                                  Moved(narrow, Pose2(4.2, -8.0, 0.7)), testing::ParallelPark(3.0), narrow};
  for (Scenario& w : worlds) w.vehicle = testing::Hunter2Vehicle();  // one planner, one vehicle
  HybridAStar::Options o;
  o.max_planning_time_s = 120.0;
  HybridAStar reused(testing::Hunter2Vehicle().model, o);
  for (std::size_t k = 0; k < worlds.size(); ++k) {
    const World w(worlds[k]);
    const HybridAStarResult a = reused.Plan(w.scenario.start, w.scenario.goal, *w.checker);
    const Planned fresh = PlanIn(w, o);
    ASSERT_EQ(a.status, HybridAStarStatus::kFound) << "world " << k << ": " << a.BriefReport();
    ASSERT_EQ(fresh.result.status, a.status) << "world " << k;
    EXPECT_EQ(fresh.result.statistics.expansions, a.statistics.expansions) << "world " << k;
    EXPECT_EQ(fresh.result.statistics.nodes_generated, a.statistics.nodes_generated) << "world " << k;
    ASSERT_EQ(fresh.result.path.size(), a.path.size()) << "world " << k;
    for (std::size_t i = 0; i < a.path.size(); ++i)
      EXPECT_EQ(fresh.result.path.poses[i].pose, a.path.poses[i].pose) << "world " << k << " pose " << i;
  }
}

TEST(HybridAStarScenarios, GearSwitchPenaltyRemovesDirectionChanges) {
  // Without shots (a shot is the shortest Reeds-Shepp path, whatever its cusps) the search alone
  // decides; in `open` the unpenalised search backs up once, the penalised one does not.
  HybridAStar::Options o;
  o.analytic_shot_interval = 0;
  o.goal_position_tolerance_m = 0.5;
  o.goal_heading_tolerance_rad = 0.3;
  const World w(testing::Open());
  const Planned unpenalised = PlanIn(w, o);
  o.gear_switch_penalty = 20.0;
  const Planned penalised = PlanIn(w, o);
  ExpectGoodPath(w, penalised);
  ExpectGoodPath(w, unpenalised);
  EXPECT_LT(penalised.result.statistics.direction_changes, unpenalised.result.statistics.direction_changes);
  EXPECT_FALSE(HasReverse(penalised.result.path));
}

TEST(HybridAStarScenarios, TheFirstMoveIsNotAGearSwitch) {
  // The goal 3 m straight behind the start: reversing from the start changes no gear, so the
  // penalty must not be charged (the start has no direction yet).
  HybridAStar::Options o;
  o.analytic_shot_interval = 0;
  o.gear_switch_penalty = 10.0;
  Scenario s = testing::Open();
  s.start = Pose2(10.0, 10.0, 0.0);
  s.goal = Pose2(7.0, 10.0, 0.0);
  const World w(s);
  const Planned p = PlanIn(w, o);
  ExpectGoodPath(w, p);
  EXPECT_TRUE(HasReverse(p.result.path));
  EXPECT_EQ(p.result.statistics.direction_changes, 0);
  EXPECT_LT(p.result.statistics.path_cost, o.gear_switch_penalty) << p.result.BriefReport();
}

TEST(HybridAStarScenarios, AStartHeadingOfPiIsInTheLastHeadingBin) {
  // theta = pi maps to (theta + pi) / bin = heading_bins exactly, which wraps to bin 0; the
  // children's headings then straddle the wrap. With and without shots.
  for (const double theta : {kPi, -kPi, std::nextafter(kPi, 0.0)}) {
    for (const int shots : {5, 0}) {
      SCOPED_TRACE("start heading " + std::to_string(theta) + ", shot interval " + std::to_string(shots));
      HybridAStar::Options o;
      o.analytic_shot_interval = shots;
      o.goal_position_tolerance_m = 0.3;
      o.goal_heading_tolerance_rad = 0.2;
      Scenario s = testing::Open();
      s.start = Pose2(12.0, 10.0, theta);
      s.goal = Pose2(4.0, 12.0, kPi);
      const World w(s);
      ExpectGoodPath(w, PlanIn(w, o));
    }
  }
}

TEST(HybridAStarScenarios, SearchTreeIsRecordedOnRequest) {
  const World w(testing::WallGap());
  HybridAStar::Options o;
  EXPECT_TRUE(PlanIn(w, o).result.search_tree.empty());
  o.record_search_tree = true;
  const Planned p = PlanIn(w, o);
  ASSERT_EQ(p.result.status, HybridAStarStatus::kFound);
  EXPECT_EQ(static_cast<int>(p.result.search_tree.size()), p.result.statistics.nodes_generated - 1);
  for (const SearchTreeEdge& e : p.result.search_tree) {
    const double d = Distance(e.from, e.to);
    EXPECT_GT(d, 0.5 * o.max_arc_length_m);
    EXPECT_LE(d, 2.0 * o.max_arc_length_m + 1e-9);
  }
}

TEST(HybridAStarScenarios, PathSpacingIsHonoured) {
  const World w(testing::UTurn());
  HybridAStar::Options o;
  o.path_spacing_m = 0.03;
  ExpectGoodPath(w, PlanIn(w, o));
}

// ---- Failure statuses ----

TEST(HybridAStarFailures, StartInCollision) {
  World w(testing::WallGap());
  w.scenario.start = Pose2(10.0, 5.0, 0.0);  // inside the wall
  const Planned p = PlanIn(w);
  EXPECT_EQ(p.result.status, HybridAStarStatus::kStartInCollision) << p.result.message;
  EXPECT_FALSE(p.result.IsSolutionUsable());
  EXPECT_TRUE(p.result.path.empty());
}

// A checker that answers NaN in a band x in [9, 11] m across the whole map (say, over a
// corrupted map region) and elsewhere "free, nothing more known" (0, so that no clearance
// certifies a skip into the band): the search treats NaN as "may collide", so it never
// crosses the band, and a NaN at the start or goal is reported as a collision.
class NanBandChecker final : public CollisionChecker {
 public:
  explicit NanBandChecker(const CollisionChecker& inner) : inner_(inner) {}
  MapBounds Bounds() const override { return inner_.Bounds(); }
  double FreeDistance(double x, double y, double c, double s) const override {
    if (x >= 9.0 && x <= 11.0) return std::nan("");
    return std::min(inner_.FreeDistance(x, y, c, s), 0.0);
  }
  using CollisionChecker::FreeDistance;
  double SweepFactor(double k) const override { return inner_.SweepFactor(k); }
  bool RegionBlocked(double x, double y, double r) const override { return inner_.RegionBlocked(x, y, r); }

 private:
  const CollisionChecker& inner_;
};

TEST(HybridAStarFailures, NanClearanceIsACollision) {
  Scenario s = testing::Open();
  s.start = Pose2(3.0, 10.0, 0.0);
  s.goal = Pose2(17.0, 10.0, 0.0);
  const World w(s);
  const NanBandChecker nan_band(*w.checker);
  HybridAStar::Options o;
  o.max_expansions = 3000;
  o.max_planning_time_s = 120.0;
  HybridAStar planner(s.vehicle.model, o);
  const HybridAStarResult r = planner.Plan(s.start, s.goal, nan_band);
  EXPECT_FALSE(r.IsSolutionUsable()) << r.BriefReport();
  EXPECT_TRUE(r.status == HybridAStarStatus::kBudgetExhausted || r.status == HybridAStarStatus::kNoPath) << r.BriefReport();
  EXPECT_EQ(planner.Plan(Pose2(10.0, 10.0, 0.0), s.goal, nan_band).status, HybridAStarStatus::kStartInCollision);
  EXPECT_EQ(planner.Plan(s.start, Pose2(10.0, 10.0, 0.0), nan_band).status, HybridAStarStatus::kGoalInCollision);
  // Without the band the same problem is solved (the test above is not vacuous).
  EXPECT_TRUE(planner.Plan(s.start, s.goal, *w.checker).IsSolutionUsable());
}

TEST(HybridAStarFailures, GoalInCollision) {
  World w(testing::WallGap());
  w.scenario.goal = Pose2(10.0, 5.0, kPi / 2);
  EXPECT_EQ(PlanIn(w).result.status, HybridAStarStatus::kGoalInCollision);
}

TEST(HybridAStarFailures, StartOrGoalOutsideTheMap) {
  World w(testing::Open());
  w.scenario.start = Pose2(-1.0, 5.0, 0.0);
  EXPECT_EQ(PlanIn(w).result.status, HybridAStarStatus::kStartOutsideMap);
  World w2(testing::Open());
  w2.scenario.goal = Pose2(5.0, 25.0, 0.0);
  EXPECT_EQ(PlanIn(w2).result.status, HybridAStarStatus::kGoalOutsideMap);
}

TEST(HybridAStarFailures, NonFinitePoseIsInvalidInput) {
  World w(testing::Open());
  w.scenario.start = Pose2(std::nan(""), 5.0, 0.0);
  const Planned p = PlanIn(w);
  EXPECT_EQ(p.result.status, HybridAStarStatus::kInvalidInput);
  EXPECT_NE(p.result.message.find("start"), std::string::npos);
  World w2(testing::Open());
  w2.scenario.goal = Pose2(5.0, 5.0, INFINITY);
  EXPECT_EQ(PlanIn(w2).result.status, HybridAStarStatus::kInvalidInput);
}

// A small map with the goal enclosed by a ring of obstacles.
Scenario EnclosedGoal() {
  Scenario s{"enclosed", testing::EmptyGrid(8.0), Pose2(1.5, 1.5, 0.0), Pose2(5.5, 5.5, 0.0),
             testing::Hunter2Vehicle()};
  testing::FillRect(&s.grid, 3.5, 3.5, 7.5, 4.0);
  testing::FillRect(&s.grid, 3.5, 7.0, 7.5, 7.5);
  testing::FillRect(&s.grid, 3.5, 3.5, 4.0, 7.5);
  testing::FillRect(&s.grid, 7.0, 3.5, 7.5, 7.5);
  return s;
}

TEST(HybridAStarFailures, EnclosedGoalHasNoPath) {
  for (HybridAStarHeuristic h :
       {HybridAStarHeuristic::kPaper, HybridAStarHeuristic::kAdmissible, HybridAStarHeuristic::kObstacleAware}) {
    const World w(EnclosedGoal());
    HybridAStar::Options o;
    o.heuristic = h;
    o.max_planning_time_s = 30.0;
    const Planned p = PlanIn(w, o);
    EXPECT_EQ(p.result.status, HybridAStarStatus::kNoPath) << ToString(h) << ": " << p.result.BriefReport();
  }
}

TEST(HybridAStarFailures, TinyBudgetIsExhausted) {
  const World w(testing::NarrowGap());
  HybridAStar::Options o;
  o.max_expansions = 3;
  const Planned p = PlanIn(w, o);
  EXPECT_EQ(p.result.status, HybridAStarStatus::kBudgetExhausted);
  EXPECT_EQ(p.result.statistics.expansions, 3);
  EXPECT_NE(p.result.message.find("max_expansions"), std::string::npos);
  o.max_expansions = 1000000;
  o.max_planning_time_s = 1e-9;
  o.analytic_shot_interval = 0;
  const Planned t = PlanIn(w, o);
  EXPECT_EQ(t.result.status, HybridAStarStatus::kBudgetExhausted);
  EXPECT_NE(t.result.message.find("max_planning_time_s"), std::string::npos);
}

TEST(HybridAStarFailures, CancelPredicateStopsTheSearch) {
  const World w(testing::NarrowGap());
  HybridAStar::Options o;
  o.analytic_shot_interval = 0;
  HybridAStar planner(w.scenario.vehicle.model, o);
  int polls = 0;
  const HybridAStarResult r =
      planner.Plan(w.scenario.start, w.scenario.goal, *w.checker, [&polls]() { return ++polls >= 2; });
  EXPECT_EQ(r.status, HybridAStarStatus::kCancelled);
  EXPECT_EQ(polls, 2);
}

// A distance map with a cap reports +infinity beyond it; the checker must not read that as free
// space up to the map's border (a shot through a wall would pass with a few checks).
TEST(HybridAStarFailures, CappedDistanceMapStillBlocksAWall) {
  OccupancyGrid grid(200, 200, 0.1);
  for (int y = 0; y < 200; ++y) grid.Set(80, y, CellState::kOccupied);  // x in [8, 8.1), the whole height
  DistanceMap::Options mo;
  mo.max_distance_m = mo.d_obs_max_m = 2.0;
  DistanceMap map(mo);
  ASSERT_TRUE(map.Build(grid).ok());
  const Vehicle v = testing::Hunter2Vehicle();
  CircleFootprintChecker checker(map, v.footprint, CircleFootprintChecker::Options());
  EXPECT_LE(checker.FreeDistance(Pose2(3, 10, 0)), 2.0);  // 5 m from the wall, known only to 2 m
  HybridAStar::Options o;
  o.max_expansions = 2000;
  o.max_planning_time_s = 120.0;
  HybridAStar planner(v.model, o);
  const HybridAStarResult r = planner.Plan(Pose2(5, 10, 0), Pose2(12, 10, 0), checker);
  EXPECT_NE(r.status, HybridAStarStatus::kFound) << r.BriefReport();
  for (const PathPose& p : r.path.poses) EXPECT_FALSE(FootprintCollides(grid, v.footprint, p.pose)) << p.pose;
}

// A search spread over many Resume calls (each with a tiny expansion budget) ends exactly where
// one uninterrupted search does: the same path after the same number of expansions.
TEST(HybridAStarResume, ResumedSearchEqualsOneUninterruptedSearch) {
  for (HybridAStarHeuristic h : {HybridAStarHeuristic::kPaper, HybridAStarHeuristic::kObstacleAware}) {
    SCOPED_TRACE(ToString(h));
    const World w(testing::NarrowGap());
    HybridAStar::Options o;
    o.heuristic = h;
    o.max_planning_time_s = 120.0;
    const Planned whole = PlanIn(w, o);
    ASSERT_EQ(whole.result.status, HybridAStarStatus::kFound) << whole.result.BriefReport();
    ASSERT_GT(whole.result.statistics.expansions, 20) << "the scenario must need several slices";

    o.max_expansions = 7;
    HybridAStar sliced(w.scenario.vehicle.model, o);
    HybridAStarResult r = sliced.Plan(w.scenario.start, w.scenario.goal, *w.checker);
    int calls = 1;
    while (r.status == HybridAStarStatus::kBudgetExhausted) {
      ASSERT_TRUE(sliced.CanResume());
      EXPECT_EQ(sliced.search_start(), w.scenario.start);
      EXPECT_EQ(sliced.search_goal(), w.scenario.goal);
      r = sliced.Resume(*w.checker);
      ASSERT_LT(++calls, 10000);
    }
    ASSERT_EQ(r.status, HybridAStarStatus::kFound) << r.BriefReport();
    EXPECT_FALSE(sliced.CanResume());
    EXPECT_GT(calls, 2);
    EXPECT_EQ(r.statistics.expansions, whole.result.statistics.expansions);
    EXPECT_EQ(r.statistics.nodes_generated, whole.result.statistics.nodes_generated);
    ASSERT_EQ(r.path.size(), whole.result.path.size());
    for (std::size_t i = 0; i < r.path.size(); ++i) {
      EXPECT_EQ(r.path.poses[i].pose, whole.result.path.poses[i].pose) << "pose " << i;
      EXPECT_EQ(r.path.poses[i].direction, whole.result.path.poses[i].direction) << "pose " << i;
    }
  }
}

// The Resume tests' search: `budget` expansions a call, a goal tolerance, no shots.
HybridAStar::Options ResumeOptions(int budget, bool record_tree = false) {
  HybridAStar::Options o;
  o.max_expansions = budget;
  o.analytic_shot_interval = 0;
  o.goal_position_tolerance_m = 0.5;
  o.goal_heading_tolerance_rad = 0.3;
  o.max_planning_time_s = 120.0;
  o.record_search_tree = record_tree;
  return o;
}

// The Resume tests' world: 20 m x 20 m, empty until the test drops boxes of cells into it (both
// the grid, for the exact footprint check, and the distance map), the Hunter 2.0 going from
// (5, 10) to (15, 10) unless the test moves them.
struct OpenFieldForResume {
  explicit OpenFieldForResume(const HybridAStar::Options& options)
      : grid(200, 200, 0.1), vehicle(testing::Hunter2Vehicle()) {
    EXPECT_TRUE(map.Build(grid).ok());
    checker = std::make_unique<CircleFootprintChecker>(map, vehicle.footprint, CircleFootprintChecker::Options());
    planner = std::make_unique<HybridAStar>(vehicle.model, options);
  }
  HybridAStarResult Plan() { return planner->Plan(start, goal, *checker); }
  // Occupies cells [x0, x1] x [y0, y1] (clipped to the grid) and updates the distance map.
  void DropBox(int x0, int x1, int y0, int y1) {
    AddBox(x0, x1, y0, y1);
    UpdateMap();
  }
  // The same in two steps: boxes added to the grid, then one distance map update for them all.
  void AddBox(int x0, int x1, int y0, int y1) {
    for (int y = std::max(0, y0); y <= std::min(grid.height() - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(grid.width() - 1, x1); ++x) {
        if (grid.IsOccupied(x, y)) continue;
        added.push_back({x, y});
        grid.Set(x, y, CellState::kOccupied);
      }
  }
  void UpdateMap() {
    ASSERT_TRUE(map.ExchangeObstacles(added, {}).ok());
    ASSERT_TRUE(map.Update().ok());
    added.clear();
  }
  std::vector<CellIndex> added;
  // Resumes until the search ends; the path must then be free for the exact body.
  void ResumeToAFreePath(HybridAStarResult* r) {
    int calls = 0;
    while (r->status == HybridAStarStatus::kBudgetExhausted && ++calls < 100000) *r = planner->Resume(*checker);
    ASSERT_EQ(r->status, HybridAStarStatus::kFound) << r->BriefReport();
    for (std::size_t i = 0; i < r->path.size(); ++i)
      EXPECT_FALSE(FootprintCollides(grid, vehicle.footprint, r->path.poses[i].pose))
          << "pose " << i << " " << r->path.poses[i].pose;
  }
  OccupancyGrid grid;
  DistanceMap map;
  Vehicle vehicle;
  std::unique_ptr<CircleFootprintChecker> checker;
  std::unique_ptr<HybridAStar> planner;
  Pose2 start{5, 10, 0}, goal{15, 10, 0};
};

// On a map updated between slices, an open node or a ray traced after the update must not lean
// on what was certified on the old map: a box dropped across the way is driven round.
TEST(HybridAStarResume, UpdatedMapIsCheckedAgain) {
  OpenFieldForResume w(ResumeOptions(1));
  HybridAStarResult r = w.Plan();
  ASSERT_EQ(r.status, HybridAStarStatus::kBudgetExhausted);
  w.DropBox(90, 100, 85, 115);
  w.ResumeToAFreePath(&r);
}

// A box dropped onto motions the search traced before the update: the way to the goal the
// resumed search finds first runs through it, so Resume must check it again, drop it and every
// node grown through the box, and find the way round.
TEST(HybridAStarResume, PathThroughAnObstacleDroppedOnTracedMotionsIsNotReturned) {
  OpenFieldForResume w(ResumeOptions(4, /*record_tree=*/true));
  HybridAStarResult r = w.Plan();
  ASSERT_EQ(r.status, HybridAStarStatus::kBudgetExhausted);
  // The greedy search has gone straight for the goal: its tree already reaches past the box
  // dropped below (x in [9, 10.1] m, y in [8.5, 11.6] m), right behind it.
  bool crossed = false;
  for (const SearchTreeEdge& e : r.search_tree) crossed = crossed || (e.to.x() > 10.5 && std::abs(e.to.y() - 10.0) < 1.0);
  ASSERT_TRUE(crossed) << "the first slice must have traced motions across the box";
  w.DropBox(90, 100, 85, 115);
  w.ResumeToAFreePath(&r);
  EXPECT_GE(r.statistics.stale_paths_dropped, 1);
}

// Random boxes dropped between the slices of random searches (with shots and without, the
// paper's heuristic and the obstacle-aware one): a path Resume returns is free on the final map
// for the exact body, and it says "no path" only where a fresh search on that map does too.
TEST(HybridAStarResume, RandomUpdatesBetweenSlicesNeverGiveACollidingPathOrAFalseNoPath) {
  std::mt19937 rng(7);
  auto uniform = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  int resumed = 0, found = 0, dropped = 0;
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    HybridAStar::Options o = ResumeOptions(2 << uniform(0, 3));
    o.analytic_shot_interval = trial % 3 == 0 ? 0 : (trial % 3 == 1 ? 1 : 5);
    o.heuristic = trial % 2 ? HybridAStarHeuristic::kObstacleAware : HybridAStarHeuristic::kPaper;
    OpenFieldForResume w(o);
    auto add_random_box = [&](int max_height) {
      const int x0 = uniform(70, 139), y0 = uniform(20, 179);
      w.AddBox(x0, x0 + uniform(2, 15), y0, y0 + uniform(2, max_height));
    };
    for (int b = uniform(0, 6); b > 0; --b) add_random_box(40);  // before the search
    w.UpdateMap();
    w.start = Pose2(uniform(3, 6), uniform(5, 14), 0.0);
    w.goal = Pose2(uniform(14, 17), uniform(5, 14), (uniform(0, 6) - 3) * 0.4);
    HybridAStarResult r = w.Plan();
    if (r.status != HybridAStarStatus::kBudgetExhausted) continue;
    ++resumed;
    for (int change = uniform(1, 3); change > 0 && r.status == HybridAStarStatus::kBudgetExhausted; --change) {
      for (int b = uniform(1, 3); b > 0; --b) add_random_box(trial % 4 == 3 ? 170 : 60);
      w.UpdateMap();
      for (int slice = uniform(1, 4); slice > 0 && r.status == HybridAStarStatus::kBudgetExhausted; --slice)
        r = w.planner->Resume(*w.checker);
    }
    for (int calls = 0; r.status == HybridAStarStatus::kBudgetExhausted && calls < 100000; ++calls)
      r = w.planner->Resume(*w.checker);
    dropped += r.statistics.stale_paths_dropped;
    if (r.status == HybridAStarStatus::kFound) {
      ++found;
      for (const PathPose& p : r.path.poses) EXPECT_FALSE(FootprintCollides(w.grid, w.vehicle.footprint, p.pose)) << p.pose;
    } else if (r.status == HybridAStarStatus::kNoPath) {
      o.max_expansions = 200000;
      EXPECT_NE(HybridAStar(w.vehicle.model, o).Plan(w.start, w.goal, *w.checker).status, HybridAStarStatus::kFound)
          << r.BriefReport();
    }
  }
  // Most resumed trials reach the goal, some through ways that the updates made stale.
  EXPECT_GE(found, 10) << resumed << " trials resumed";
  EXPECT_GE(dropped, 2) << found << " of " << resumed << " resumed trials found a path";
}

// The start or the goal covered by the update: Resume says so instead of searching on.
TEST(HybridAStarResume, StartOrGoalCoveredByTheUpdateEndsTheSearch) {
  for (const bool cover_start : {true, false}) {
    OpenFieldForResume w(ResumeOptions(1));
    ASSERT_EQ(w.Plan().status, HybridAStarStatus::kBudgetExhausted);
    const Pose2& covered = cover_start ? w.start : w.goal;
    const int cx = static_cast<int>(covered.x() / 0.1), cy = static_cast<int>(covered.y() / 0.1);
    w.DropBox(cx - 2, cx + 2, cy - 2, cy + 2);
    const HybridAStarResult r = w.planner->Resume(*w.checker);
    EXPECT_EQ(r.status, cover_start ? HybridAStarStatus::kStartInCollision : HybridAStarStatus::kGoalInCollision)
        << r.BriefReport();
    EXPECT_FALSE(w.planner->CanResume());
  }
}

// The revision that tells Resume whether it may trust what it measured: it changes with the
// map's state and with the checker's body, and a checker over a plain field promises nothing.
TEST(HybridAStarResume, CheckerRevisionFollowsTheMapAndTheBody) {
  OccupancyGrid grid(50, 50, 0.1);
  DistanceMap map;
  EXPECT_EQ(map.revision(), 0u);
  ASSERT_TRUE(map.Build(grid).ok());
  const Footprint body = Footprint::Hunter2();
  const CircleFootprintChecker a(map, body, CircleFootprintChecker::Options());
  const CircleFootprintChecker b(map, body, CircleFootprintChecker::Options());
  const std::uint64_t before = a.Revision();
  EXPECT_NE(before, 0u);
  EXPECT_EQ(b.Revision(), before);  // same map state, same body
  Footprint wider = body;
  wider.width_m += 0.1;
  EXPECT_NE(CircleFootprintChecker(map, wider, CircleFootprintChecker::Options()).Revision(), before);
  ASSERT_TRUE(map.Update().ok());  // nothing pending: nothing changed
  EXPECT_EQ(a.Revision(), before);
  ASSERT_TRUE(map.Occupy({25, 25}).ok());
  ASSERT_TRUE(map.Update().ok());
  EXPECT_NE(a.Revision(), before);
  DistanceMap other;
  ASSERT_TRUE(other.Build(grid).ok());  // the same cells, another map: another revision
  EXPECT_NE(other.revision(), map.revision());
  const MapBounds bounds = a.Bounds();
  EXPECT_EQ(CircleFootprintChecker(map.DistanceField(), bounds, 0.1, body, CircleFootprintChecker::Options()).Revision(),
            0u);
}

TEST(HybridAStarResume, NothingToResumeIsInvalidInput) {
  const World w(testing::NarrowGap());
  HybridAStar planner(w.scenario.vehicle.model);
  EXPECT_FALSE(planner.CanResume());
  EXPECT_EQ(planner.Resume(*w.checker).status, HybridAStarStatus::kInvalidInput);
  // A finished search cannot be resumed either, and a failed Plan drops a resumable one.
  HybridAStar::Options o;
  o.max_planning_time_s = 120.0;
  HybridAStar found(w.scenario.vehicle.model, o);
  ASSERT_EQ(found.Plan(w.scenario.start, w.scenario.goal, *w.checker).status, HybridAStarStatus::kFound);
  EXPECT_FALSE(found.CanResume());
  EXPECT_EQ(found.Resume(*w.checker).status, HybridAStarStatus::kInvalidInput);
  o.max_expansions = 3;
  HybridAStar small(w.scenario.vehicle.model, o);
  ASSERT_EQ(small.Plan(w.scenario.start, w.scenario.goal, *w.checker).status, HybridAStarStatus::kBudgetExhausted);
  EXPECT_TRUE(small.CanResume());
  EXPECT_EQ(small.Plan(Pose2(std::nan(""), 0.0, 0.0), w.scenario.goal, *w.checker).status,
            HybridAStarStatus::kInvalidInput);
  EXPECT_FALSE(small.CanResume());
}

}  // namespace
}  // namespace rteb
