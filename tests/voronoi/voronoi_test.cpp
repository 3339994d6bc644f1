// The generalised Voronoi diagram, d_vor and the field F = A·S·R after a full build.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/voronoi/distance_map.hpp"
#include "voronoi_scenarios.hpp"

namespace rteb {
namespace {

using voronoi_scenarios::RandomBlocks;

std::vector<CellIndex> ObstacleCells(const OccupancyGrid& g, bool wall) {
  std::vector<CellIndex> s;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.At(x, y) != CellState::kFree) s.push_back({x, y});
  if (wall) voronoi_scenarios::AppendWallRing(g, &s);
  return s;
}

double Dist(int x, int y, CellIndex o) { return std::hypot(double(x - o.x), double(y - o.y)); }

TEST(Voronoi, TwoNearestObstaclesWithinOneCell) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const bool wall = seed % 2 == 0;
    const OccupancyGrid g = RandomBlocks(60 + 15 * static_cast<int>(seed), 0.12, 100 + seed, 1, 6);
    DistanceMap::Options o;
    o.outside = wall ? OutsideMapPolicy::kWall : OutsideMapPolicy::kFree;
    DistanceMap map(o);
    ASSERT_TRUE(map.Build(g).ok());
    const auto obstacles = ObstacleCells(g, wall);
    int voronoi_cells = 0;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        if (!map.IsVoronoi(x, y)) continue;
        ++voronoi_cells;
        ASSERT_EQ(g.At(x, y), CellState::kFree);
        const CellIndex o1 = map.NearestObstacle(x, y);
        const double d1 = map.ObstacleDistance(x, y) / g.resolution();
        double d2 = std::numeric_limits<double>::infinity();
        for (const CellIndex& ob : obstacles)
          if (std::abs(ob.x - o1.x) > 1 || std::abs(ob.y - o1.y) > 1) d2 = std::min(d2, Dist(x, y, ob));
        EXPECT_LE(d2 - d1, 1.0 + 1e-9) << "cell (" << x << ", " << y << ") seed " << seed;
      }
    EXPECT_GT(voronoi_cells, 50) << "seed " << seed;
  }
}

void CheckCorridorCentre(int gap_rows) {
  // Walls on rows 0 and gap_rows + 1, free rows in between; centre at (gap_rows + 1) / 2.
  const int h = gap_rows + 2;
  OccupancyGrid g(120, h, 0.1);
  for (int x = 0; x < 120; ++x) {
    g.Set(x, 0, CellState::kOccupied);
    g.Set(x, h - 1, CellState::kOccupied);
  }
  DistanceMap map;
  ASSERT_TRUE(map.Build(g).ok());
  const double centre = (h - 1) / 2.0;
  for (int x = 10; x < 110; ++x) {
    int on_column = 0;
    for (int y = 0; y < h; ++y) {
      if (!map.IsVoronoi(x, y)) continue;
      ++on_column;
      EXPECT_LE(std::abs(y - centre), 1.0) << "x " << x << " y " << y;
    }
    EXPECT_GE(on_column, 1) << "x " << x;
  }
}

TEST(Voronoi, StraightCorridorCentreLine) {
  CheckCorridorCentre(19);  // centre row exists
  CheckCorridorCentre(20);  // centre between two rows
  CheckCorridorCentre(3);
}

TEST(Voronoi, SpurPruningRemovesConcaveCornerBisector) {
  // Obstacles along the bottom row and the left column: a concave 90 degree corner; the raw
  // diagram has the corner's bisector x = y, pruning removes it.
  OccupancyGrid g(61, 61, 0.1);
  for (int k = 0; k < 61; ++k) {
    g.Set(k, 0, CellState::kOccupied);
    g.Set(0, k, CellState::kOccupied);
  }
  auto count_bisector = [&](bool prune) {
    DistanceMap::Options o;
    o.prune_spurs = prune;
    DistanceMap map(o);
    EXPECT_TRUE(map.Build(g).ok());
    int n = 0;
    for (int k = 8; k < 55; ++k)  // a few cells from the tip the discrete angle is still > 100 deg
      for (int d = -1; d <= 1; ++d) n += map.IsVoronoi(k, k + d);
    return n;
  };
  EXPECT_GT(count_bisector(false), 30);
  EXPECT_EQ(count_bisector(true), 0);
  // A corridor's centre line survives pruning.
  OccupancyGrid c(80, 13, 0.1);
  for (int x = 0; x < 80; ++x) {
    c.Set(x, 0, CellState::kOccupied);
    c.Set(x, 12, CellState::kOccupied);
  }
  DistanceMap::Options o;
  o.prune_spurs = true;
  DistanceMap map(o);
  ASSERT_TRUE(map.Build(c).ok());
  for (int x = 10; x < 70; ++x) EXPECT_TRUE(map.IsVoronoi(x, 6)) << x;
}

TEST(Voronoi, VoronoiDistanceEqualsBruteForce) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const OccupancyGrid g = RandomBlocks(70 + 20 * static_cast<int>(seed), 0.15, 200 + seed, 2, 8, 0.05);
    DistanceMap::Options o;
    o.prune_spurs = seed == 2;
    DistanceMap map(o);
    ASSERT_TRUE(map.Build(g).ok());
    std::vector<CellIndex> vor;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x)
        if (map.IsVoronoi(x, y)) vor.push_back({x, y});
    ASSERT_FALSE(vor.empty());
    int bad = 0;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        long best = std::numeric_limits<long>::max();
        for (const CellIndex& v : vor) {
          const long dx = x - v.x, dy = y - v.y;
          best = std::min(best, dx * dx + dy * dy);
        }
        bad += std::abs(map.VoronoiDistance(x, y) - std::sqrt(double(best)) * g.resolution()) > 1e-9;
      }
    EXPECT_EQ(bad, 0) << "seed " << seed;
  }
}

double ExpectedField(double d, double dv, const DistanceMap::Options& o) {
  if (d >= o.d_obs_max_m) return 0.0;
  if (d == 0.0) return 1.0;
  const double a = o.falloff == VoronoiFalloff::kPaper ? 1.0 - std::pow(d / o.d_obs_max_m, 2)
                                                       : std::pow((o.d_obs_max_m - d) / o.d_obs_max_m, 2);
  const double s = o.lambda_v_m / (o.lambda_v_m + d);
  const double r = std::isinf(dv) ? 1.0 : dv / (d + dv);
  return a * s * r;
}

TEST(VoronoiField, MatchesTheFormula) {
  const OccupancyGrid g = RandomBlocks(150, 0.12, 77, 2, 10, 0.05);
  for (VoronoiFalloff falloff : {VoronoiFalloff::kPaper, VoronoiFalloff::kDolgov}) {
    DistanceMap::Options o;
    o.falloff = falloff;
    o.d_obs_max_m = 1.2;
    o.lambda_v_m = 0.4;
    DistanceMap map(o);
    ASSERT_TRUE(map.Build(g).ok());
    int obstacles = 0, voronoi = 0, beyond = 0, between = 0;
    for (int y = 0; y < 150; ++y)
      for (int x = 0; x < 150; ++x) {
        const double d = map.ObstacleDistance(x, y);
        const double f = map.FieldValue(x, y);
        EXPECT_NEAR(f, ExpectedField(d, map.VoronoiDistance(x, y), o), 1e-6);
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
        if (g.At(x, y) == CellState::kOccupied) {
          EXPECT_EQ(f, 1.0);
          ++obstacles;
        } else if (map.IsVoronoi(x, y)) {
          EXPECT_EQ(f, 0.0);
          ++voronoi;
        } else if (d >= o.d_obs_max_m) {
          EXPECT_EQ(f, 0.0);
          ++beyond;
        } else if (f > 0.0 && f < 1.0) {
          ++between;
        }
      }
    EXPECT_GT(obstacles, 100);
    EXPECT_GT(voronoi, 100);
    EXPECT_GT(beyond, 10);
    EXPECT_GT(between, 1000);
  }
}

TEST(VoronoiField, DecreasesAwayFromAnObstacleTowardsTheDiagram) {
  // Corridor between two walls: F falls from 1 at a wall to 0 on the centre line.
  OccupancyGrid g(60, 23, 0.1);
  for (int x = 0; x < 60; ++x) {
    g.Set(x, 0, CellState::kOccupied);
    g.Set(x, 22, CellState::kOccupied);
  }
  DistanceMap map;
  ASSERT_TRUE(map.Build(g).ok());
  for (int y = 0; y < 11; ++y) EXPECT_GT(map.FieldValue(30, y), map.FieldValue(30, y + 1)) << y;
  EXPECT_EQ(map.FieldValue(30, 11), 0.0);
}

}  // namespace
}  // namespace rteb
