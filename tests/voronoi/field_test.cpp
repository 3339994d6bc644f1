// The continuous Field2D views: interpolation at cell centres, gradients against central finite
// differences, out-of-map continuity, concurrent use.
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/voronoi/distance_map.hpp"
#include "voronoi_scenarios.hpp"

namespace rteb {
namespace {

using voronoi_scenarios::RandomBlocks;

// Largest relative error of the analytic gradient against central differences over random
// points whose 4x4 support does not straddle a kink... Kinks of the cubic are at cell centres
// (knots), so points are kept a margin away from them.
void CheckGradients(const Field2D& f, const OccupancyGrid& g, std::uint32_t seed, double* worst_rel, int* checked) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, g.width() + 2.0);
  const double h = 1e-6;
  for (int k = 0; k < 3000; ++k) {
    const double gx = u(rng), gy = u(rng);
    // Stay away from the knots (cell centres, i + 0.5) where the cubic's third derivative jumps.
    const double fx = gx - 0.5 - std::floor(gx - 0.5), fy = gy - 0.5 - std::floor(gy - 0.5);
    if (fx < 0.01 || fx > 0.99 || fy < 0.01 || fy > 0.99) continue;
    const Eigen::Vector2d p = g.GridToWorld({gx, gy});
    Eigen::Vector2d grad;
    f.Evaluate(p.x(), p.y(), &grad);
    const double ddx = (f(p.x() + h, p.y()) - f(p.x() - h, p.y())) / (2 * h);
    const double ddy = (f(p.x(), p.y() + h) - f(p.x(), p.y() - h)) / (2 * h);
    const Eigen::Vector2d fd(ddx, ddy);
    const double scale = std::max(1e-2, fd.norm());
    *worst_rel = std::max(*worst_rel, (grad - fd).norm() / scale);
    ++*checked;
  }
}

TEST(DistanceMapField, InterpolatesTheCellValuesAtCellCentres) {
  const OccupancyGrid g = RandomBlocks(70, 0.15, 21, 2, 7, 0.1, Pose2(1.0, -2.0, -0.7));
  DistanceMap map;
  ASSERT_TRUE(map.Build(g).ok());
  for (int y = 0; y < 70; y += 2)
    for (int x = 0; x < 70; x += 2) {
      const Eigen::Vector2d c = g.CellCenter(x, y);
      EXPECT_NEAR(map.DistanceField()(c.x(), c.y()), map.ObstacleDistance(x, y), 1e-5);
      EXPECT_NEAR(map.VoronoiField()(c.x(), c.y()), map.FieldValue(x, y), 1e-6);
    }
}

TEST(DistanceMapField, GradientsMatchFiniteDifferences) {
  for (OutsideMapPolicy policy : {OutsideMapPolicy::kFree, OutsideMapPolicy::kWall}) {
    const OccupancyGrid g = RandomBlocks(60, 0.15, 4, 2, 8, 0.1, Pose2(0.5, 0.25, 0.3));
    DistanceMap::Options o;
    o.outside = policy;
    DistanceMap map(o);
    ASSERT_TRUE(map.Build(g).ok());
    double worst_d = 0.0, worst_f = 0.0;
    int n_d = 0, n_f = 0;
    CheckGradients(map.DistanceField(), g, 1, &worst_d, &n_d);
    CheckGradients(map.VoronoiField(), g, 2, &worst_f, &n_f);
    EXPECT_GT(n_d, 2000);
    EXPECT_GT(n_f, 2000);
    EXPECT_LE(worst_d, 1e-3) << ToString(policy);
    EXPECT_LE(worst_f, 1e-3) << ToString(policy);
  }
}

// Beyond d_obs_max the Voronoi field is exactly 0 with a zero gradient (the lookup skips the
// interpolation there); walking out of an obstacle's reach, it falls continuously to that 0.
TEST(DistanceMapField, VoronoiFieldFallsContinuouslyToAnExactZero) {
  OccupancyGrid g(100, 100, 0.1);
  for (int y = 45; y < 55; ++y)
    for (int x = 20; x < 24; ++x) g.Set(x, y, CellState::kOccupied);
  DistanceMap map;
  ASSERT_TRUE(map.Build(g).ok());
  double previous = map.VoronoiField()(2.45, 5.0);
  EXPECT_GT(previous, 0.0);
  int zeros = 0;
  for (double x = 2.45; x < 8.0; x += 0.01) {
    Eigen::Vector2d grad;
    const double f = map.VoronoiField().Evaluate(x, 5.0, &grad);
    EXPECT_LT(std::abs(f - previous), 0.02) << x;  // no jump where the shortcut starts
    previous = f;
    if (x > 2.4 + 2.0 + 0.3) {  // every sample of the 4x4 support is beyond d_obs_max
      EXPECT_EQ(f, 0.0) << x;
      EXPECT_EQ(grad.norm(), 0.0) << x;
      ++zeros;
    }
  }
  EXPECT_GT(zeros, 200);
}

TEST(DistanceMapField, ContinuousAcrossTheMapBorder) {
  const OccupancyGrid g = RandomBlocks(40, 0.2, 9, 2, 6, 0.1);
  for (OutsideMapPolicy policy : {OutsideMapPolicy::kFree, OutsideMapPolicy::kWall}) {
    DistanceMap::Options o;
    o.outside = policy;
    DistanceMap map(o);
    ASSERT_TRUE(map.Build(g).ok());
    // Walk across the left border and across the far corner in tiny steps: no jumps.
    for (const Field2D* f : {&map.DistanceField(), &map.VoronoiField()}) {
      double prev = (*f)(-0.5, 1.234);
      for (int k = 1; k <= 2000; ++k) {
        const double x = -0.5 + k * 0.0005;
        const double v = (*f)(x, 1.234);
        EXPECT_LT(std::abs(v - prev), 0.01) << "x = " << x;
        prev = v;
      }
      prev = (*f)(3.5, 3.5);
      for (int k = 1; k <= 2000; ++k) {
        const double v = (*f)(3.5 + k * 0.0005, 3.5 + k * 0.0005);
        EXPECT_LT(std::abs(v - prev), 0.01);
        prev = v;
      }
      // Far outside and non-finite input stay finite.
      EXPECT_TRUE(std::isfinite((*f)(1e15, -1e15)));
      EXPECT_TRUE(std::isfinite((*f)(std::nan(""), 0.0)));
    }
    if (policy == OutsideMapPolicy::kWall) {
      EXPECT_NEAR(map.DistanceField()(-1.0, 2.0), 0.0, 1e-12);
      EXPECT_NEAR(map.VoronoiField()(-1.0, 2.0), 1.0, 1e-12);
    }
  }
}

TEST(DistanceMapField, SafeForConcurrentEvaluation) {
  const OccupancyGrid g = RandomBlocks(100, 0.2, 17);
  DistanceMap map;
  ASSERT_TRUE(map.Build(g).ok());
  auto sweep = [&](double* out) {
    double s = 0.0;
    for (int k = 0; k < 20000; ++k) {
      Eigen::Vector2d grad;
      s += map.DistanceField().Evaluate(0.0005 * k, 0.0003 * k, &grad) + grad.x();
      s += map.VoronoiField()(0.0004 * k, 0.0005 * k) + map.ObstacleDistanceAt(0.0005 * k, 0.0004 * k);
    }
    *out = s;
  };
  double a = 0.0, b = 0.0, ref = 0.0;
  std::thread t1(sweep, &a), t2(sweep, &b);
  t1.join();
  t2.join();
  sweep(&ref);
  EXPECT_DOUBLE_EQ(a, ref);
  EXPECT_DOUBLE_EQ(b, ref);
}

}  // namespace
}  // namespace rteb
