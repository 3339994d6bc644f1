// The MRPB maps (380 x 380 at 0.1 m): sampled cells against brute force, incremental batches
// against the full rebuild.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/core/map_io.hpp"
#include "rteb/voronoi/distance_map.hpp"

namespace rteb {
namespace {

class MrpbMaps : public ::testing::TestWithParam<const char*> {};

TEST_P(MrpbMaps, SampledCellsEqualBruteForceAndIncrementalAgrees) {
  const std::string yaml = std::string(RTEB_DATA_DIR) + "/maps/mrpb/" + GetParam() + "/map.yaml";
  Result<OccupancyGrid> loaded = LoadRosMap(yaml);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  OccupancyGrid grid = loaded.value();
  DistanceMap map;  // unknown = obstacle, outside free
  ASSERT_TRUE(map.Build(grid).ok());
  std::vector<CellIndex> obstacles;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      if (grid.At(x, y) != CellState::kFree) obstacles.push_back({x, y});
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> px(0, grid.width() - 1), py(0, grid.height() - 1);
  for (int k = 0; k < 400; ++k) {
    const int x = px(rng), y = py(rng);
    long best = std::numeric_limits<long>::max();
    for (const CellIndex& o : obstacles) {
      const long dx = x - o.x, dy = y - o.y;
      best = std::min(best, dx * dx + dy * dy);
    }
    EXPECT_NEAR(map.ObstacleDistance(x, y), std::sqrt(double(best)) * grid.resolution(), 1e-9);
  }
  // 30 batches: a 5x5 block appears somewhere free, another disappears.
  std::vector<CellIndex> placed;
  for (int b = 0; b < 30; ++b) {
    std::vector<CellIndex> added, removed;
    const int x0 = px(rng), y0 = py(rng);
    for (int y = y0; y < std::min(grid.height(), y0 + 5); ++y)
      for (int x = x0; x < std::min(grid.width(), x0 + 5); ++x)
        if (grid.At(x, y) == CellState::kFree) added.push_back({x, y});
    if (b % 3 == 2) removed.swap(placed);
    ASSERT_TRUE(map.ExchangeObstacles(added, removed).ok());
    for (const auto& c : added) grid.Set(c, CellState::kOccupied);
    for (const auto& c : removed) grid.Set(c, CellState::kFree);
    placed.insert(placed.end(), added.begin(), added.end());
    ASSERT_TRUE(map.Update().ok());
  }
  DistanceMap full;
  ASSERT_TRUE(full.Build(grid).ok());
  long differing = 0, voronoi_differing = 0;
  double max_err = 0.0;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      const double e = std::abs(map.ObstacleDistance(x, y) - full.ObstacleDistance(x, y)) / grid.resolution();
      max_err = std::max(max_err, e);
      differing += e > 1e-9;
      voronoi_differing += map.IsVoronoi(x, y) != full.IsVoronoi(x, y);
    }
  EXPECT_LE(max_err, 0.06);
  EXPECT_LE(static_cast<double>(differing), 0.0005 * static_cast<double>(grid.size()));
  EXPECT_LE(static_cast<double>(voronoi_differing), 0.0005 * static_cast<double>(grid.size()));
}

INSTANTIATE_TEST_SUITE_P(Voronoi, MrpbMaps,
                         ::testing::Values("office02", "maze", "shopping_mall_partially_unknown"));

}  // namespace
}  // namespace rteb
