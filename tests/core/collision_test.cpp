#include "rteb/core/collision.hpp"

#include <random>

#include <gtest/gtest.h>

namespace rteb {
namespace {

// Brute force: sample the rectangle densely and test whether any sample lies strictly inside a
// blocking cell. Used as the reference for the separating-axis check.
bool SampledCollides(const OccupancyGrid& g, const Footprint& fp, const Pose2& pose) {
  const int n = 120;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const Eigen::Vector2d p_robot(-fp.rear_m + fp.length() * i / n, -fp.width_m / 2 + fp.width_m * j / n);
      const Eigen::Vector2d gp = g.WorldToGrid(pose.Transform(p_robot));
      const int cx = static_cast<int>(std::floor(gp.x())), cy = static_cast<int>(std::floor(gp.y()));
      if (!g.InBounds(cx, cy) || g.IsOccupied(cx, cy)) return true;
    }
  }
  return false;
}

TEST(FootprintCollides, FreeAndBlocked) {
  OccupancyGrid g(100, 100, 0.1);
  const Footprint fp = Footprint::Hunter2();
  EXPECT_FALSE(FootprintCollides(g, fp, Pose2(5.0, 5.0, 0.3)));
  g.Set(55, 50, CellState::kOccupied);  // under the body at (5, 5, 0)
  EXPECT_TRUE(FootprintCollides(g, fp, Pose2(5.0, 5.0, 0.0)));
  EXPECT_FALSE(FootprintCollides(g, fp, Pose2(5.0, 7.0, 0.0)));
  // Outside the grid.
  EXPECT_TRUE(FootprintCollides(g, fp, Pose2(0.1, 5.0, 0.0)));
  CollisionPolicy open;
  open.outside_is_occupied = false;
  EXPECT_FALSE(FootprintCollides(g, fp, Pose2(0.1, 5.0, 0.0), open));
  // Unknown cells.
  g.Set(55, 50, CellState::kUnknown);
  EXPECT_FALSE(FootprintCollides(g, fp, Pose2(5.0, 5.0, 0.0)));
  CollisionPolicy cautious;
  cautious.unknown_is_occupied = true;
  EXPECT_TRUE(FootprintCollides(g, fp, Pose2(5.0, 5.0, 0.0), cautious));
  EXPECT_TRUE(FootprintCollides(g, fp, Pose2(std::nan(""), 5.0, 0.0)));
  EXPECT_TRUE(FootprintCollides(OccupancyGrid(), fp, Pose2()));
}

TEST(FootprintCollides, AgreesWithDenseSamplingOnRandomMaps) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> pos(0.5, 5.5), ang(-kPi, kPi);
  const Footprint fp{0.6, 0.2, 0.45};
  int disagreements = 0, collisions = 0;
  for (int trial = 0; trial < 400; ++trial) {
    OccupancyGrid g(60, 60, 0.1, Pose2(0.0, 0.0, 0.0));
    std::bernoulli_distribution occ(0.01);
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x)
        if (occ(rng)) g.Set(x, y, CellState::kOccupied);
    const Pose2 pose(pos(rng), pos(rng), ang(rng));
    const bool exact = FootprintCollides(g, fp, pose);
    const bool sampled = SampledCollides(g, fp, pose);
    collisions += exact;
    // Sampling can only miss a cell that the rectangle just clips, never invent one.
    if (sampled && !exact) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(collisions, 40);  // the test must exercise both outcomes
  EXPECT_LT(collisions, 390);
}

}  // namespace
}  // namespace rteb
