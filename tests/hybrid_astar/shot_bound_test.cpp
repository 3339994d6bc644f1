// The hybrid A* shot bound (a private header of rteb::hybrid_astar): no Reeds–Shepp path from a
// free pose to the goal that is collision-free at every sample is as short as the bound, the
// bound rules out many of the blocked ones, and searches are the same with and without it. Also
// the 2-D cost-to-go of the same header on huge maps.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obstacle_heuristic.hpp"
#include "rteb/core/collision.hpp"
#include "rteb/core/field2d.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/hybrid_astar/reeds_shepp.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "support/scenario_worlds.hpp"

namespace rteb {
namespace hybrid_astar_detail {
namespace {

using testing::Scenario;

// 25 m x 25 m: the 50 m worlds' car (4 m x 2 m, turning radius 7.5 m) with the start and the
// goal on either side of a 1 m wall whose only opening is at the far end (y >= 18 m), so that
// every shot from the start's side fails: wall50 at half its size. (For a car whose rear axle
// sits near its rear bumper, as the Hunter 2.0's, the checker can block no cell at any heading,
// and the bound knows nothing; it serves large cars on large maps.)
Scenario FarOpening() {
  Scenario s{"far_opening", testing::EmptyGrid(25.0), Pose2(4.0, 4.0, 0.0), Pose2(21.0, 6.0, kPi),
             testing::LargeCar()};
  testing::FillRect(&s.grid, 12.0, 0.0, 13.0, 18.0);
  return s;
}

struct World {
  explicit World(const Scenario& s) : scenario(s) {
    EXPECT_TRUE(map.Build(s.grid).ok());
    checker = std::make_unique<CircleFootprintChecker>(map, s.vehicle.footprint, CircleFootprintChecker::Options());
  }
  Scenario scenario;
  DistanceMap map;
  std::unique_ptr<CircleFootprintChecker> checker;
};

TEST(ShotBound, NoFreeShotIsAsShortAsTheBound) {
  constexpr double kStep = 0.05;  // the search's sampling step on 0.1 m maps
  std::mt19937_64 rng(3);
  const World w(FarOpening());
  const Scenario& s = w.scenario;
  const ReedsShepp rs(s.vehicle.model.MinTurningRadius());
  for (double cell : {0.5, 1.0}) {
    ShotBound bound;
    bound.Build(*w.checker, w.checker->Bounds(), cell, kStep, s.goal);
    // As many poses on the start's side (blocked shots) as on the goal's, where most shots are
    // free and the bound comes within about half of the straighter ones' lengths.
    std::uniform_real_distribution<double> start_side(0.0, 12.0), goal_side(13.0, 25.0), uy(0.0, 25.0),
        ut(-kPi, kPi);
    int free_shots = 0, bounded = 0;
    double tightest = 0.0;  // the largest ratio of the bound to a free shot's length
    for (int i = 0; i < 800; ++i) {
      const Pose2 from(i % 2 ? goal_side(rng) : start_side(rng), uy(rng), ut(rng));
      if (!w.checker->IsFree(from)) continue;
      const ReedsSheppPath path = rs.Shortest(from, s.goal);
      std::vector<PathPose> samples;
      ReedsShepp::Sample(from, path, kStep, false, &samples);
      bool free = true;
      for (std::size_t k = 0; free && k < samples.size(); ++k)
        free = !FootprintCollides(s.grid, s.vehicle.footprint, samples[k].pose);
      const double lower = bound.Lower(from.x(), from.y());
      if (free) {
        ++free_shots;
        EXPECT_GT(path.length_m, lower) << "from " << from << ", cell " << cell;
        tightest = std::max(tightest, lower / path.length_m);
      } else {
        bounded += path.length_m <= lower;
      }
    }
    EXPECT_GT(free_shots, 60) << "cell " << cell;
    EXPECT_GT(bounded, 20) << "cell " << cell;
    EXPECT_GT(tightest, 0.4) << "cell " << cell;
  }
}

TEST(ShotBound, UnreachableCellsBoundEveryShotAndOutsideTheMapNothingIsKnown) {
  // The goal's side closed off: no shot from the start's side can pass.
  Scenario s = FarOpening();
  testing::FillRect(&s.grid, 12.0, 18.0, 13.0, 25.0);
  const World w(s);
  ShotBound bound;
  bound.Build(*w.checker, w.checker->Bounds(), 0.5, 0.05, s.goal);
  EXPECT_EQ(bound.Lower(4.0, 4.0), std::numeric_limits<double>::infinity());
  EXPECT_LT(bound.Lower(-1.0, 4.0), 0.0);
  EXPECT_LT(bound.Lower(s.goal.x(), s.goal.y()), 0.0);  // at the goal: nothing to rule out
}

TEST(ShotBound, AGoalOnTheFarBorderIsOnTheGrid) {
  // The map bounds include their borders; so must the grid (a goal there once left every cell
  // "unreachable", which ruled out every shot). A body that lies ahead of its reference point
  // (rear_m < 0) can have that point on the border.
  Scenario s = FarOpening();
  s.vehicle.footprint = Footprint{1.0, -0.2, 0.6};
  const World w(s);
  const MapBounds b = w.checker->Bounds();
  ShotBound bound;
  bound.Build(*w.checker, b, 0.5, 0.05, Pose2(b.width_m, 6.0, kPi));
  const double lower = bound.Lower(21.0, 6.0);
  EXPECT_GE(lower, 0.0);
  EXPECT_LT(lower, 4.0);  // 4 m from the goal
  bound.Build(*w.checker, b, 0.5, 0.05, Pose2(b.width_m + 1.0, 6.0, kPi));  // off the map: nothing known
  EXPECT_LT(bound.Lower(21.0, 6.0), 0.0);
}

// The same clearance everywhere.
class UniformClearance final : public Field2D {
 public:
  explicit UniformClearance(double d) : d_(d) {}
  double Evaluate(double, double, Eigen::Vector2d* gradient) const override {
    if (gradient) gradient->setZero();
    return d_;
  }

 private:
  double d_;
};

// 200 km x 200 km of open space (1.6e11 cells of 0.5 m) for the 50 m worlds' car.
struct HugeOpenMap {
  static MapBounds Bounds() {
    MapBounds b;
    b.width_m = b.height_m = 2e5;
    b.resolution_m = 0.1;
    return b;
  }
  MapBounds bounds = Bounds();  // (before the checker, which is built from it)
  UniformClearance field{100.0};
  CircleFootprintChecker checker{field, bounds, 0.0, testing::LargeCar().footprint, CircleFootprintChecker::Options()};
};

TEST(ShotBound, HugeMapsGetCoarserCells) {
  // The bound caps the cells at 4 M (about 100 m here), and stays a valid bound, below the
  // straight line through the open space, if weaker.
  const HugeOpenMap w;
  ShotBound bound;
  bound.Build(w.checker, w.bounds, 0.5, 0.05, Pose2(1000.0, 1000.0, 0.0));
  const double straight = std::hypot(4000.0, 4000.0), lower = bound.Lower(5000.0, 5000.0);
  EXPECT_LT(lower, straight);
  EXPECT_GT(lower, 0.5 * straight);
  EXPECT_LT(bound.Lower(1000.0, 1000.0), 0.0);
}

TEST(ObstacleHeuristic, HugeMapsGetCoarserCells) {
  // The 2-D cost-to-go of kAdmissible and kObstacleAware: capped at 4 M cells as well (without
  // the cap, 1.6e11 cells), and still a lower bound of the distance through the open space, if
  // a weaker one.
  const HugeOpenMap w;
  ObstacleHeuristic heuristic;
  heuristic.Build(w.checker, w.bounds, 0.5, Pose2(1000.0, 1000.0, 0.0));
  const double straight = std::hypot(4000.0, 4000.0), lower = heuristic.Lookup(5000.0, 5000.0);
  EXPECT_LE(lower, straight);
  EXPECT_GT(lower, 0.5 * straight);
  // The cells are coarse indeed: a point 14 m from the goal shares its cell (0.5 m cells would
  // put it 20 diagonal steps away).
  EXPECT_EQ(heuristic.Distance(1010.0, 1010.0), 0.0);
  EXPECT_TRUE(std::isfinite(heuristic.Distance(5000.0, 5000.0)));
}

TEST(ShotBound, SearchesAreTheSameWithAndWithoutIt) {
  // (Also on a map whose origin is shifted and rotated.)
  Scenario moved = FarOpening();
  {
    const Pose2 to(-37.5, 12.25, 0.6);
    moved.grid = OccupancyGrid(moved.grid.width(), moved.grid.height(), moved.grid.resolution(), to);
    for (int y = 0; y < moved.grid.height(); ++y)
      for (int x = 0; x < moved.grid.width(); ++x) moved.grid.Set(x, y, FarOpening().grid.At(x, y));
    moved.start = to * moved.start;
    moved.goal = to * moved.goal;
  }
  for (const Scenario& s : {FarOpening(), moved, testing::NarrowGap()}) {
    const World w(s);
    HybridAStar::Options with, without;
    with.max_planning_time_s = without.max_planning_time_s = 120.0;
    with.xy_bin_m = without.xy_bin_m = s.name == "far_opening" ? 1.0 : 0.5;  // (keeps the test quick)
    without.bound_analytic_shots = false;
    const HybridAStarResult a = HybridAStar(s.vehicle.model, with).Plan(s.start, s.goal, *w.checker);
    const HybridAStarResult b = HybridAStar(s.vehicle.model, without).Plan(s.start, s.goal, *w.checker);
    ASSERT_EQ(a.status, HybridAStarStatus::kFound) << s.name;
    ASSERT_EQ(b.status, HybridAStarStatus::kFound) << s.name;
    ASSERT_EQ(a.path.size(), b.path.size()) << s.name;
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path.poses[i].pose, b.path.poses[i].pose) << s.name;
    EXPECT_EQ(a.statistics.expansions, b.statistics.expansions) << s.name;
    EXPECT_EQ(a.statistics.analytic_shots, b.statistics.analytic_shots) << s.name;
    EXPECT_EQ(b.statistics.analytic_shots_bounded, 0) << s.name;
    EXPECT_LE(a.statistics.collision_checks, b.statistics.collision_checks) << s.name;
    if (s.name == "far_opening") {
      EXPECT_GT(a.statistics.analytic_shots_bounded, a.statistics.analytic_shots / 4) << a.BriefReport();
    }
  }
}

}  // namespace
}  // namespace hybrid_astar_detail
}  // namespace rteb
