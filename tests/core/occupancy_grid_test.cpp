#include "rteb/core/occupancy_grid.hpp"

#include <random>

#include <gtest/gtest.h>

namespace rteb {
namespace {

TEST(OccupancyGrid, ConstructionAndBounds) {
  OccupancyGrid g(30, 20, 0.1, Pose2(-1.0, -2.0, 0.0));
  EXPECT_EQ(g.width(), 30);
  EXPECT_EQ(g.height(), 20);
  EXPECT_EQ(g.size(), 600u);
  EXPECT_EQ(g.Count(CellState::kFree), 600u);
  EXPECT_TRUE(g.InBounds(0, 0));
  EXPECT_TRUE(g.InBounds(29, 19));
  EXPECT_FALSE(g.InBounds(30, 0));
  EXPECT_FALSE(g.InBounds(0, -1));
  EXPECT_THROW(g.Set(30, 0, CellState::kOccupied), std::out_of_range);
  EXPECT_EQ(g.AtOr(-1, 0, CellState::kOccupied), CellState::kOccupied);
  g.Set(3, 4, CellState::kOccupied);
  EXPECT_TRUE(g.IsOccupied(3, 4));
  EXPECT_EQ(g.Count(CellState::kOccupied), 1u);
  EXPECT_TRUE(OccupancyGrid().empty());
}

TEST(OccupancyGrid, BadConstructionThrows) {
  EXPECT_THROW(OccupancyGrid(0, 5, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, -1, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, std::nan("")), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.1, Pose2(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(1 << 15, 1 << 15, 0.1), std::invalid_argument);
}

TEST(OccupancyGrid, WorldCellRoundTripWithRotatedOrigin) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (double yaw : {0.0, 0.3, -2.0}) {
    OccupancyGrid g(50, 40, 0.05, Pose2(1.0, -0.5, yaw));
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector2d p(u(rng), u(rng));
      EXPECT_NEAR((g.GridToWorld(g.WorldToGrid(p)) - p).norm(), 0.0, 1e-12);
    }
    for (int y = 0; y < g.height(); y += 7) {
      for (int x = 0; x < g.width(); x += 7) {
        EXPECT_EQ(g.WorldToCell(g.CellCenter(x, y)), (CellIndex{x, y}));
        EXPECT_TRUE(g.ContainsWorld(g.CellCenter(x, y)));
      }
    }
  }
}

TEST(OccupancyGrid, CellCentresFollowTheOrigin) {
  OccupancyGrid g(10, 10, 0.5, Pose2(-2.0, 1.0, 0.0));
  EXPECT_NEAR(g.CellCenter(0, 0).x(), -1.75, 1e-12);
  EXPECT_NEAR(g.CellCenter(0, 0).y(), 1.25, 1e-12);
  EXPECT_EQ(g.WorldToCell({-2.0 + 0.5 * 3 + 0.01, 1.0 + 0.5 * 7 + 0.49}), (CellIndex{3, 7}));
  EXPECT_FALSE(g.ContainsWorld({-2.01, 1.5}));
  EXPECT_FALSE(g.ContainsWorld({3.0, 1.5}));  // x = -2 + 10 * 0.5 is the open upper edge
}

}  // namespace
}  // namespace rteb
