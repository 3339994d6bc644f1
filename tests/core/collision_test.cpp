#include "rteb/core/collision.hpp"

#include <algorithm>
#include <array>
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

// Reference separating-axis test, every projection computed from the corners.
bool ReferenceOverlap(const std::array<Eigen::Vector2d, 4>& rect, int cx, int cy) {
  const std::array<Eigen::Vector2d, 4> cell = {Eigen::Vector2d(cx, cy), Eigen::Vector2d(cx + 1, cy),
                                               Eigen::Vector2d(cx + 1, cy + 1), Eigen::Vector2d(cx, cy + 1)};
  const std::array<Eigen::Vector2d, 4> axes = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                               (rect[1] - rect[0]).normalized(), (rect[3] - rect[0]).normalized()};
  auto project = [](const std::array<Eigen::Vector2d, 4>& pts, const Eigen::Vector2d& axis, double* lo, double* hi) {
    *lo = *hi = pts[0].dot(axis);
    for (const auto& p : pts) {
      *lo = std::min(*lo, p.dot(axis));
      *hi = std::max(*hi, p.dot(axis));
    }
  };
  for (const auto& axis : axes) {
    double a_lo, a_hi, b_lo, b_hi;
    project(rect, axis, &a_lo, &a_hi);
    project(cell, axis, &b_lo, &b_hi);
    if (a_hi <= b_lo + 1e-9 || b_hi <= a_lo + 1e-9) return false;
  }
  return true;
}

// The precomputed test agrees with the reference on rectangles against the cells around them:
// rotated at random, axis-aligned on whole cells (edges lie on cell edges and only touch), and
// rotated with their lowest corner exactly on the middle of a cell's top edge (the corner touches
// the cell below it, which only the grid's y axis separates).
TEST(RectCellTest, AgreesWithTheReferenceSeparatingAxisTest) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), len(0.2, 4.0), ang(-kPi, kPi), acute(0.05, 0.5 * kPi - 0.05);
  std::uniform_int_distribution<int> whole(-3, 3), quarter(-2, 2);
  int overlaps = 0, tests = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::array<Eigen::Vector2d, 4> rect;
    if (trial % 3 == 0) {
      const Pose2 on_lattice(whole(rng), whole(rng), 0.5 * kPi * quarter(rng));
      rect = Footprint{1.0 * (1 + trial % 2), 1.0, 2.0}.Corners(on_lattice);
    } else if (trial % 3 == 1) {
      rect = Footprint{len(rng), len(rng), len(rng)}.Corners(Pose2(pos(rng), pos(rng), ang(rng)));
    } else {
      const double a = acute(rng);
      const Eigen::Vector2d v0(whole(rng) + 0.5, whole(rng));  // inside the top edge of the cell below
      const Eigen::Vector2d d1 = len(rng) * Eigen::Vector2d(std::cos(a), std::sin(a));
      const Eigen::Vector2d d2 = len(rng) * Eigen::Vector2d(-std::sin(a), std::cos(a));
      rect = {v0, v0 + d1, v0 + d1 + d2, v0 + d2};
    }
    const detail::RectCellTest test(rect);
    for (int cy = -6; cy <= 6; ++cy) {
      for (int cx = -6; cx <= 6; ++cx) {
        const bool got = test.Overlaps(cx, cy);
        ASSERT_EQ(got, ReferenceOverlap(rect, cx, cy)) << "trial " << trial << " cell " << cx << ", " << cy;
        overlaps += got;
        ++tests;
      }
    }
  }
  EXPECT_GT(overlaps, tests / 50);
}

// Reference: the reference test on every cell of the rectangle's bounding box.
bool BoundingBoxCollides(const OccupancyGrid& g, const Footprint& fp, const Pose2& pose,
                         const CollisionPolicy& policy) {
  std::array<Eigen::Vector2d, 4> rect = fp.Corners(pose);
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  for (auto& p : rect) {
    p = g.WorldToGrid(p);
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  for (int cy = static_cast<int>(std::floor(min_y)); cy <= static_cast<int>(std::floor(max_y)); ++cy) {
    for (int cx = static_cast<int>(std::floor(min_x)); cx <= static_cast<int>(std::floor(max_x)); ++cx) {
      const bool blocks = g.InBounds(cx, cy) ? g.At(cx, cy) == CellState::kOccupied ||
                                                   (g.At(cx, cy) == CellState::kUnknown && policy.unknown_is_occupied)
                                             : policy.outside_is_occupied;
      if (blocks && ReferenceOverlap(rect, cx, cy)) return true;
    }
  }
  return false;
}

// FootprintCollides agrees exactly with the reference scan: rotated grids, poses across the
// grid's border, unknown cells, every combination of the policy's two switches.
TEST(FootprintCollides, AgreesWithTheBoundingBoxReference) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-0.8, 3.8), ang(-kPi, kPi);
  const Footprint fps[] = {Footprint{0.6, 0.2, 0.45}, Footprint::Hunter2()};
  int collisions = 0, checks = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Pose2 origin = trial % 3 == 0 ? Pose2(0.3, -0.2, 0.4) : Pose2();
    // Every fifth grid is 5 x 5 cells, narrower than the footprint: rows whose span leaves the
    // grid on both sides.
    const int side = trial % 5 == 0 ? 5 : 30;
    OccupancyGrid g(side, side, 0.1, origin);
    std::bernoulli_distribution occupied(0.02), unknown(0.02);
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        if (occupied(rng)) g.Set(x, y, CellState::kOccupied);
        else if (unknown(rng)) g.Set(x, y, CellState::kUnknown);
      }
    const Pose2 pose = origin * (side == 5 ? Pose2(0.25 + 0.1 * pos(rng), 0.25 + 0.1 * pos(rng), ang(rng))
                                           : Pose2(pos(rng), pos(rng), ang(rng)));
    for (const bool unknown_blocks : {false, true}) {
      for (const bool outside_blocks : {false, true}) {
        CollisionPolicy policy;
        policy.unknown_is_occupied = unknown_blocks;
        policy.outside_is_occupied = outside_blocks;
        const bool got = FootprintCollides(g, fps[trial % 2], pose, policy);
        ASSERT_EQ(got, BoundingBoxCollides(g, fps[trial % 2], pose, policy)) << "trial " << trial;
        collisions += got;
        ++checks;
      }
    }
  }
  EXPECT_GT(collisions, checks / 10);  // both outcomes are exercised
  EXPECT_LT(collisions, checks - checks / 10);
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
