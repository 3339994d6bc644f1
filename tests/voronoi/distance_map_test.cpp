// d_obs: the exact rebuild against brute force, per-cell and world queries, options, errors.
#include "rteb/voronoi/distance_map.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "voronoi_scenarios.hpp"

namespace rteb {
namespace {

using voronoi_scenarios::RandomBlocks;
using voronoi_scenarios::RandomCells;

using Site = CellIndex;

// Every obstacle cell (per the unknown policy) plus, for the wall policy, the ring of wall cells.
std::vector<Site> Obstacles(const OccupancyGrid& g, const DistanceMap::Options& o) {
  std::vector<Site> s;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const CellState c = g.At(x, y);
      if (c == CellState::kOccupied || (c == CellState::kUnknown && o.unknown_cells == UnknownCellPolicy::kObstacle))
        s.push_back({x, y});
    }
  if (o.outside == OutsideMapPolicy::kWall) voronoi_scenarios::AppendWallRing(g, &s);
  return s;
}

double BruteDistanceCells(const std::vector<Site>& sites, int x, int y) {
  long best = std::numeric_limits<long>::max();
  for (const Site& s : sites) {
    const long dx = x - s.x, dy = y - s.y;
    best = std::min(best, dx * dx + dy * dy);
  }
  return sites.empty() ? std::numeric_limits<double>::infinity() : std::sqrt(static_cast<double>(best));
}

// Compares every cell's d_obs and label with brute force; returns the number of mismatches.
int CountMismatches(const OccupancyGrid& g, const DistanceMap::Options& o) {
  DistanceMap map(o);
  EXPECT_TRUE(map.Build(g).ok());
  const auto sites = Obstacles(g, o);
  int bad = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      double want = BruteDistanceCells(sites, x, y) * g.resolution();
      if (want > o.max_distance_m) want = std::numeric_limits<double>::infinity();
      const double got = map.ObstacleDistance(x, y);
      const bool same = std::isinf(want) ? std::isinf(got) : std::abs(got - want) <= 1e-9;
      if (!same) ++bad;
      const CellIndex n = map.NearestObstacle(x, y);
      if (std::isinf(want)) {
        if (n.x != -1 || n.y != -1) ++bad;
      } else {
        // The label is the smallest (x, then y) of the nearest obstacles (the documented tie rule).
        const long want_sq = std::lround(std::pow(BruteDistanceCells(sites, x, y), 2));
        CellIndex first{std::numeric_limits<int>::max(), 0};
        for (const Site& s : sites) {
          const long dx = x - s.x, dy = y - s.y;
          if (dx * dx + dy * dy == want_sq && (s.x < first.x || (s.x == first.x && s.y < first.y))) first = {s.x, s.y};
        }
        if (n != first) ++bad;
      }
    }
  return bad;
}

TEST(DistanceMapOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(DistanceMap::Options().IsValid(&why)) << why;
}

TEST(DistanceMapOptions, InvalidFieldsAreNamed) {
  auto check = [](DistanceMap::Options o, const char* field) {
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(DistanceMap{o}, std::invalid_argument);
  };
  DistanceMap::Options o;
  o.d_obs_max_m = 0.0;
  check(o, "d_obs_max_m");
  o = {};
  o.d_obs_max_m = std::numeric_limits<double>::infinity();
  check(o, "d_obs_max_m");
  o = {};
  o.lambda_v_m = std::nan("");
  check(o, "lambda_v_m");
  o = {};
  o.max_distance_m = -1.0;
  check(o, "max_distance_m");
  o = {};
  o.max_distance_m = std::nan("");
  check(o, "max_distance_m");
  o = {};
  o.max_distance_m = 0.5 * o.d_obs_max_m;  // the field would drop to 0 at the cap
  check(o, "max_distance_m");
  o.d_obs_max_m = o.max_distance_m;
  EXPECT_TRUE(o.IsValid(nullptr));
  o = {};
  o.spur_min_angle_rad = 4.0;
  check(o, "spur_min_angle_rad");
  o = {};
  o.outside = static_cast<OutsideMapPolicy>(7);
  check(o, "outside");
  EXPECT_STREQ(ToString(OutsideMapPolicy::kWall), "wall");
  EXPECT_STREQ(ToString(UnknownCellPolicy::kFree), "free");
  EXPECT_STREQ(ToString(VoronoiFalloff::kDolgov), "dolgov");
}

TEST(DistanceMap, EmptyGridIsAnError) {
  DistanceMap map;
  const Status st = map.Build(OccupancyGrid());
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("empty"), std::string::npos);
  EXPECT_FALSE(map.built());
  EXPECT_EQ(map.ObstacleDistanceAt(0.0, 0.0), 0.0);
  EXPECT_FALSE(map.Update().ok());
  EXPECT_FALSE(map.Occupy({0, 0}).ok());
}

TEST(DistanceMap, OutOfRangeCellsAreErrors) {
  DistanceMap map;
  ASSERT_TRUE(map.Build(OccupancyGrid(10, 8, 0.1)).ok());
  EXPECT_FALSE(map.Occupy({10, 0}).ok());
  EXPECT_FALSE(map.Clear({0, -1}).ok());
  const Status st = map.ExchangeObstacles({{1, 1}, {3, 9}}, {});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("(3, 9)"), std::string::npos) << st.message();
  // Nothing was applied: (1, 1) is still free after an update.
  ASSERT_TRUE(map.Update().ok());
  EXPECT_TRUE(std::isinf(map.ObstacleDistance(1, 1)));
}

TEST(DistanceMap, FullBuildEqualsBruteForceOnRandomMaps) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const int side = 50 + static_cast<int>(seed) * 12;  // 62 .. 122
    const OccupancyGrid g = RandomBlocks(side, 0.05 + 0.03 * seed, seed, 1, 8);
    DistanceMap::Options o;
    EXPECT_EQ(CountMismatches(g, o), 0) << "seed " << seed;
    o.outside = OutsideMapPolicy::kWall;
    EXPECT_EQ(CountMismatches(g, o), 0) << "seed " << seed << " wall";
  }
}

TEST(DistanceMap, FullBuildEqualsBruteForceSparseAndRectangular) {
  // Sparse isolated cells exercise long-range labels; 300 cells a side, non-square too.
  const OccupancyGrid g1 = RandomCells(300, 120, 0.004, 0.004, 11);
  DistanceMap::Options o;
  EXPECT_EQ(CountMismatches(g1, o), 0);
  o.unknown_cells = UnknownCellPolicy::kFree;
  o.outside = OutsideMapPolicy::kWall;
  EXPECT_EQ(CountMismatches(g1, o), 0);
  const OccupancyGrid g2 = RandomCells(57, 211, 0.02, 0.0, 12);
  EXPECT_EQ(CountMismatches(g2, DistanceMap::Options()), 0);
  // A single obstacle.
  OccupancyGrid g3(90, 70, 0.05);
  g3.Set(13, 61, CellState::kOccupied);
  EXPECT_EQ(CountMismatches(g3, DistanceMap::Options()), 0);
}

TEST(DistanceMap, MaxDistanceCapsTheTransform) {
  const OccupancyGrid g = RandomCells(120, 100, 0.002, 0.0, 5);
  DistanceMap::Options o;
  o.max_distance_m = o.d_obs_max_m = 1.05;  // 10.5 cells
  EXPECT_EQ(CountMismatches(g, o), 0);
}

TEST(DistanceMap, NoObstacleMeansInfinity) {
  DistanceMap map;
  ASSERT_TRUE(map.Build(OccupancyGrid(20, 10, 0.1)).ok());
  EXPECT_TRUE(std::isinf(map.ObstacleDistance(3, 3)));
  EXPECT_TRUE(std::isinf(map.ObstacleDistanceAt(0.5, 0.5)));
  EXPECT_EQ(map.NearestObstacle(3, 3), (CellIndex{-1, -1}));
  Eigen::Vector2d grad;
  const double d = map.DistanceField().Evaluate(1.0, 0.5, &grad);
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_GE(d, std::hypot(21.0, 11.0) * 0.1 - 1e-5);  // the documented ceiling
  EXPECT_NEAR(grad.norm(), 0.0, 1e-9);
}

TEST(DistanceMap, UnknownCellPolicy) {
  OccupancyGrid g(30, 30, 0.1);
  g.Set(10, 10, CellState::kUnknown);
  DistanceMap::Options o;
  o.unknown_cells = UnknownCellPolicy::kObstacle;
  DistanceMap blocked(o);
  ASSERT_TRUE(blocked.Build(g).ok());
  EXPECT_DOUBLE_EQ(blocked.ObstacleDistance(10, 13), 0.3);
  o.unknown_cells = UnknownCellPolicy::kFree;
  DistanceMap free_map(o);
  ASSERT_TRUE(free_map.Build(g).ok());
  EXPECT_TRUE(std::isinf(free_map.ObstacleDistance(10, 13)));
}

TEST(DistanceMap, WorldLookupMatchesCellsAndOutsidePolicy) {
  const Pose2 origin(-3.0, 2.0, 0.4);
  const OccupancyGrid g = RandomBlocks(80, 0.1, 3, 2, 6, 0.1, origin);
  for (OutsideMapPolicy policy : {OutsideMapPolicy::kFree, OutsideMapPolicy::kWall}) {
    DistanceMap::Options o;
    o.outside = policy;
    DistanceMap map(o);
    ASSERT_TRUE(map.Build(g).ok());
    EXPECT_EQ(map.width(), 80);
    EXPECT_EQ(map.height(), 80);
    EXPECT_DOUBLE_EQ(map.resolution(), 0.1);
    EXPECT_EQ(map.origin(), origin);
    EXPECT_EQ(map.frame_id(), "map");
    for (int y = 0; y < 80; y += 3)
      for (int x = 0; x < 80; x += 3) {
        const Eigen::Vector2d c = g.CellCenter(x, y);
        EXPECT_EQ(map.WorldToCell(c.x(), c.y()), (CellIndex{x, y}));
        EXPECT_NEAR(map.ObstacleDistanceAt(c.x(), c.y()), map.ObstacleDistance(x, y), 1e-5);
      }
    // Outside the map: 0 beyond the wall, the nearest border cell's value when free.
    const Eigen::Vector2d out = g.GridToWorld({-5.0, 40.5});
    const double expect = policy == OutsideMapPolicy::kWall ? 0.0 : map.ObstacleDistance(0, 40);
    EXPECT_NEAR(map.ObstacleDistanceAt(out.x(), out.y()), expect, 1e-5);
    const Eigen::Vector2d far = g.GridToWorld({1e12, -1e12});
    const double expect_far = policy == OutsideMapPolicy::kWall ? 0.0 : map.ObstacleDistance(79, 0);
    EXPECT_NEAR(map.ObstacleDistanceAt(far.x(), far.y()), expect_far, 1e-5);
    const double nan = std::nan("");
    EXPECT_TRUE(std::isfinite(map.ObstacleDistanceAt(nan, 1.0)) || std::isinf(map.ObstacleDistanceAt(nan, 1.0)));
    // Per-cell queries out of range follow the same policy.
    EXPECT_NEAR(map.ObstacleDistance(-3, 40), expect, 1e-5);
  }
}

TEST(DistanceMap, WallPolicyBoundsDistancesByTheBorder) {
  DistanceMap::Options o;
  o.outside = OutsideMapPolicy::kWall;
  DistanceMap map(o);
  ASSERT_TRUE(map.Build(OccupancyGrid(21, 9, 0.5)).ok());
  EXPECT_DOUBLE_EQ(map.ObstacleDistance(0, 4), 0.5);
  EXPECT_DOUBLE_EQ(map.ObstacleDistance(10, 4), 2.5);  // 5 cells to the wall at y = -1 or y = 9
  const CellIndex n = map.NearestObstacle(0, 4);
  EXPECT_EQ(n, (CellIndex{-1, 4}));
}

TEST(DistanceMap, MoveKeepsFieldsValid) {
  const OccupancyGrid g = RandomBlocks(60, 0.1, 8);
  DistanceMap a;
  ASSERT_TRUE(a.Build(g).ok());
  const double before = a.DistanceField()(2.0, 3.0);
  const double at = a.ObstacleDistanceAt(2.0, 3.0);
  DistanceMap b(std::move(a));
  EXPECT_DOUBLE_EQ(b.DistanceField()(2.0, 3.0), before);
  EXPECT_DOUBLE_EQ(b.ObstacleDistanceAt(2.0, 3.0), at);
  DistanceMap c;
  c = std::move(b);
  EXPECT_DOUBLE_EQ(c.DistanceField()(2.0, 3.0), before);
}

}  // namespace
}  // namespace rteb
