#include "rteb/hybrid_astar/collision_checker.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/core/collision.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "support/scenario_worlds.hpp"

namespace rteb {
namespace {

// Analytic clearance to one round obstacle: |p - c| - R (may be negative inside).
class DiscClearance : public Field2D {
 public:
  DiscClearance(Eigen::Vector2d c, double r) : c_(c), r_(r) {}
  double Evaluate(double x, double y, Eigen::Vector2d* gradient) const override {
    const Eigen::Vector2d d = Eigen::Vector2d(x, y) - c_;
    if (gradient) *gradient = d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
    return d.norm() - r_;
  }

 private:
  Eigen::Vector2d c_;
  double r_;
};

// Exact distance from a point to the footprint rectangle at `pose` (0 inside).
double PointToBody(const Footprint& f, const Pose2& pose, const Eigen::Vector2d& p) {
  const Eigen::Vector2d q = pose.InverseTransform(p);
  const double dx = std::max({-f.rear_m - q.x(), 0.0, q.x() - f.front_m});
  const double dy = std::max(std::abs(q.y()) - f.width_m / 2.0, 0.0);
  return std::hypot(dx, dy);
}

OccupancyGrid RandomBoxes(std::mt19937& rng) {
  OccupancyGrid grid = testing::EmptyGrid(10.0);
  std::uniform_real_distribution<double> pos(0.0, 10.0), size(0.1, 1.5);
  for (int i = 0; i < 12; ++i) {
    const double x = pos(rng), y = pos(rng);
    testing::FillRect(&grid, x, y, x + size(rng), y + size(rng));
  }
  return grid;
}

TEST(CircleFootprintChecker, FreeMeansExactlyFreeOnRandomMaps) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> pos(0.0, 10.0), ang(-kPi, kPi);
  int free_count = 0;
  for (const Footprint& f : {Footprint::Hunter2(), testing::SmallRobot().footprint}) {
    for (int m = 0; m < 5; ++m) {
      const OccupancyGrid grid = RandomBoxes(rng);
      DistanceMap map;
      ASSERT_TRUE(map.Build(grid).ok());
      const CircleFootprintChecker checker(map, f, CircleFootprintChecker::Options());
      for (int i = 0; i < 2000; ++i) {
        const Pose2 p(pos(rng), pos(rng), ang(rng));
        const double d = checker.FreeDistance(p);
        if (d < 0.0) continue;
        ++free_count;
        EXPECT_FALSE(FootprintCollides(grid, f, p)) << p;
        // The clearance certifies every displacement of the body up to d.
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        const Eigen::Vector2d t = Eigen::Vector2d(unit(rng), unit(rng)).normalized() * d * 0.999;
        EXPECT_FALSE(FootprintCollides(grid, f, Pose2(p.x() + t.x(), p.y() + t.y(), p.theta()))) << p << " d " << d;
      }
    }
  }
  EXPECT_GT(free_count, 1000);  // the test exercised the free branch
}

TEST(CircleFootprintChecker, OpenSpaceIsFreeAndTheBorderIsNot) {
  const OccupancyGrid grid = testing::EmptyGrid(10.0);
  DistanceMap map;
  ASSERT_TRUE(map.Build(grid).ok());
  const CircleFootprintChecker checker(map, Footprint::Hunter2(), CircleFootprintChecker::Options());
  EXPECT_GE(checker.FreeDistance(Pose2(5, 5, 0.3)), 0.0);
  EXPECT_LT(checker.FreeDistance(Pose2(0.1, 5, 0.0)), 0.0);  // the rear pokes out of the map
  EXPECT_LT(checker.FreeDistance(Pose2(5, 9.9, 0.0)), 0.0);
  EXPECT_NEAR(checker.Bounds().width_m, 10.0, 1e-12);
  EXPECT_NEAR(checker.Bounds().resolution_m, 0.1, 1e-12);
  EXPECT_FALSE(checker.IsFree(Pose2(std::nan(""), 5, 0)));
  // Straight to FreeDistance (IsFree rejects them first): "may collide", never a look-up off
  // the grid.
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(checker.FreeDistance(nan, 5.0, 1.0, 0.0) >= 0.0);
  EXPECT_FALSE(checker.FreeDistance(5.0, 5.0, nan, nan) >= 0.0);
  EXPECT_FALSE(checker.FreeDistance(inf, 5.0, 1.0, 0.0) >= 0.0);
  EXPECT_FALSE(checker.FreeDistance(5.0, -inf, 0.0, 1.0) >= 0.0);
}

TEST(CircleFootprintChecker, AnalyticDiscIsConservative) {
  const DiscClearance disc({5.0, 5.0}, 1.0);
  MapBounds bounds;
  bounds.width_m = bounds.height_m = 10.0;
  const Footprint f = Footprint::Hunter2();
  const CircleFootprintChecker checker(disc, bounds, 0.0, f, CircleFootprintChecker::Options());
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> pos(2.0, 8.0), ang(-kPi, kPi);
  int free_count = 0, blocked = 0;
  for (int i = 0; i < 5000; ++i) {
    const Pose2 p(pos(rng), pos(rng), ang(rng));
    const double body_to_disc = PointToBody(f, p, {5.0, 5.0}) - 1.0;
    const double d = checker.FreeDistance(p);
    if (d >= 0.0) {
      ++free_count;
      EXPECT_GE(body_to_disc, d - 1e-9) << p;
    } else {
      ++blocked;
    }
    // Far from the disc (beyond how far the covering circles reach past the body's ends, about
    // 0.25 m for this body) the checker says free.
    if (body_to_disc > 0.3) {
      EXPECT_GE(d, 0.0) << p;
    }
  }
  EXPECT_GT(free_count, 100);
  EXPECT_GT(blocked, 100);
}

TEST(CircleFootprintChecker, SweepFactorBoundsEveryBodyPoint) {
  const Footprint f = Footprint::Hunter2();
  const DiscClearance disc({50, 50}, 1.0);
  MapBounds bounds;
  bounds.width_m = bounds.height_m = 10.0;
  const CircleFootprintChecker checker(disc, bounds, 0.0, f, CircleFootprintChecker::Options());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> kappa(-1.0, 1.0), px(-f.rear_m, f.front_m), py(-f.width_m / 2, f.width_m / 2);
  for (int i = 0; i < 2000; ++i) {
    const double k = kappa(rng), x = px(rng), y = py(rng);
    EXPECT_LE(std::hypot(1.0 - k * y, k * x), checker.SweepFactor(k) + 1e-12);
  }
  EXPECT_DOUBLE_EQ(checker.SweepFactor(0.0), 1.0);
}

TEST(CircleFootprintChecker, RegionBlockedNeverBlocksAFreePose) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> pos(0.0, 10.0), ang(-kPi, kPi);
  const OccupancyGrid grid = RandomBoxes(rng);
  DistanceMap map;
  ASSERT_TRUE(map.Build(grid).ok());
  const testing::Vehicle car = testing::LargeCar();  // a large inscribed disc
  const CircleFootprintChecker checker(map, car.footprint, CircleFootprintChecker::Options());
  int blocked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Pose2 p(pos(rng), pos(rng), ang(rng));
    const bool region = checker.RegionBlocked(p.x(), p.y(), 0.2);
    blocked += region;
    if (region) {
      for (int k = 0; k < 2; ++k) {
        const Pose2 q(p.x() + 0.1 * std::cos(k), p.y() + 0.1 * std::sin(k), ang(rng));
        EXPECT_TRUE(FootprintCollides(grid, car.footprint, q)) << q;
      }
    }
  }
  EXPECT_GT(blocked, 20);
}

TEST(CircleFootprintChecker, RejectsBadConstruction) {
  DistanceMap unbuilt;
  EXPECT_THROW(CircleFootprintChecker(unbuilt, Footprint::Hunter2(), CircleFootprintChecker::Options()),
               std::invalid_argument);
  const DiscClearance disc({5, 5}, 1.0);
  MapBounds bounds;
  bounds.width_m = bounds.height_m = 10.0;
  EXPECT_THROW(CircleFootprintChecker(disc, bounds, -1.0, Footprint::Hunter2(), CircleFootprintChecker::Options()),
               std::invalid_argument);
  CircleFootprintChecker::Options bad;
  bad.num_circles = -1;
  EXPECT_THROW(CircleFootprintChecker(disc, bounds, 0.0, Footprint::Hunter2(), bad), std::invalid_argument);
  MapBounds empty;
  EXPECT_THROW(CircleFootprintChecker(disc, empty, 0.0, Footprint::Hunter2(), CircleFootprintChecker::Options()),
               std::invalid_argument);
}

}  // namespace
}  // namespace rteb
