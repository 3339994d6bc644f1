// The smoother's Ceres residuals: analytic Jacobians against central differences, and
// 0.5 * sum r^2 against Smoother::Cost.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include "analytic_worlds.hpp"
#include "rteb/smoother/smoother.hpp"
#include "smoother_costs.hpp"

namespace rteb {
namespace {

namespace si = smoother_internal;
using smoother_testing::CorridorWorld;

// Expects the analytic Jacobians of `cost` at `params` to match central differences (step 1e-6,
// error O(h^2) ~ 1e-12 on smooth pieces; the callers keep clear of the kinks). Written out
// rather than with ceres::GradientChecker, whose result holds Eigen matrices allocated inside
// libceres, which the sanitizer build frees with a different Eigen allocator.
void ExpectJacobiansMatch(const ceres::CostFunction& cost, std::vector<double*> params) {
  const int m = cost.num_residuals();
  const std::vector<std::int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jac_ptr(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    jac[k].assign(static_cast<std::size_t>(m * sizes[k]), 0.0);
    jac_ptr[k] = jac[k].data();
  }
  std::vector<double> r(static_cast<std::size_t>(m)), rp(r), rm(r);
  ASSERT_TRUE(cost.Evaluate(params.data(), r.data(), jac_ptr.data()));
  constexpr double kStep = 1e-6;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    for (int c = 0; c < sizes[k]; ++c) {
      const double saved = params[k][c];
      params[k][c] = saved + kStep;
      ASSERT_TRUE(cost.Evaluate(params.data(), rp.data(), nullptr));
      params[k][c] = saved - kStep;
      ASSERT_TRUE(cost.Evaluate(params.data(), rm.data(), nullptr));
      params[k][c] = saved;
      for (int i = 0; i < m; ++i) {
        const double numeric = (rp[static_cast<std::size_t>(i)] - rm[static_cast<std::size_t>(i)]) / (2.0 * kStep);
        const double analytic = jac[k][static_cast<std::size_t>(i * sizes[k] + c)];
        EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
            << "block " << k << ", coordinate " << c << ", residual " << i;
      }
    }
  }
}

// A Field2D that counts its lookups.
class CountingField final : public Field2D {
 public:
  explicit CountingField(const Field2D& field) : field_(field) {}
  double Evaluate(double x_m, double y_m, Eigen::Vector2d* gradient) const override {
    ++calls;
    return field_.Evaluate(x_m, y_m, gradient);
  }
  mutable int calls = 0;

 private:
  const Field2D& field_;
};

// The memo answers a repeated pass from memory with the field's own values and gradients, and
// asks the field again for every point that changed or came out of order.
TEST(SmootherCosts, FieldMemoRepeatsTheFieldExactly) {
  CorridorWorld world;
  const CountingField counted(world.voronoi);
  const si::FieldMemo memo(counted, 5);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> ux(1.0, 19.0), uy(1.05, 4.95);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 5; ++i) points.emplace_back(ux(rng), uy(rng));
  // One pass of lookups (with the gradient on every other one), each checked against the field.
  auto pass = [&](const std::vector<Eigen::Vector2d>& ps) {
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Eigen::Vector2d& p = ps[i];
      Eigen::Vector2d g, g_ref;
      const double v = memo.Evaluate(p.x(), p.y(), i % 2 == 0 ? &g : nullptr);
      EXPECT_EQ(v, world.voronoi.Evaluate(p.x(), p.y(), &g_ref));
      if (i % 2 == 0) {
        EXPECT_EQ(g, g_ref);
      }
    }
  };
  pass(points);
  EXPECT_EQ(counted.calls, 5);
  counted.calls = 0;
  pass(points);  // the same points in the same order: all answered, gradients too
  pass(points);
  EXPECT_EQ(counted.calls, 0);
  const std::vector<Eigen::Vector2d> changed = {points[0], points[1] + Eigen::Vector2d(1e-12, 0.0), points[2],
                                                points[4], points[3]};
  pass(changed);
  EXPECT_EQ(counted.calls, 3);  // the moved point and the two out of order
}

TEST(SmootherCosts, ObstacleJacobianMatchesNumericInBothForms) {
  CorridorWorld world;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(1.0, 19.0), uy(1.05, 4.95);
  for (bool squared : {true, false}) {
    const si::ObstacleCost cost(world.voronoi, 0.5, squared, 1e-3);
    for (int k = 0; k < 50; ++k) {
      double p[2] = {ux(rng), uy(rng)};
      if (std::abs(p[1] - 3.0) < 0.05 || std::abs(p[1] - 3.0) > 1.9) continue;  // the field's kinks
      ExpectJacobiansMatch(cost, {p});
    }
  }
}

TEST(SmootherCosts, ObstacleHalfSquareIsTheWeightedTerm) {
  CorridorWorld world;
  double p[2] = {4.0, 2.2};
  const double* params[] = {p};
  const double f = world.voronoi(4.0, 2.2);
  ASSERT_GT(f, 0.05);
  double r = 0.0;
  ASSERT_TRUE(si::ObstacleCost(world.voronoi, 0.5, false, 1e-3).Evaluate(params, &r, nullptr));
  EXPECT_NEAR(0.5 * r * r, 0.5 * (f + 1e-3), 1e-12);
  ASSERT_TRUE(si::ObstacleCost(world.voronoi, 0.5, true, 1e-3).Evaluate(params, &r, nullptr));
  EXPECT_NEAR(0.5 * r * r, 0.5 * f * f, 1e-12);
}

TEST(SmootherCosts, CurvatureJacobianMatchesNumericWhenActiveAndInactive) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const si::CurvatureCost cost(0.3, 0.6);
  int active = 0, inactive = 0;
  for (int k = 0; k < 200; ++k) {
    double p0[2] = {0.0 + 0.1 * u(rng), 0.0 + 0.1 * u(rng)};
    double p1[2] = {0.5 + 0.1 * u(rng), 0.0 + 0.1 * u(rng)};
    double p2[2] = {1.0 + 0.3 * u(rng), 0.5 * u(rng)};
    const double kappa = si::PointCurvature({p0[0], p0[1]}, {p1[0], p1[1]}, {p2[0], p2[1]});
    if (std::abs(kappa - 0.6) < 0.05) continue;  // the hinge's kink
    (kappa > 0.6 ? active : inactive)++;
    ExpectJacobiansMatch(cost, {p0, p1, p2});
  }
  EXPECT_GT(active, 20);
  EXPECT_GT(inactive, 10);
}

TEST(SmootherCosts, CurvatureResidualIsScaledHinge) {
  const si::CurvatureCost cost(0.3, 0.6);
  // A 90-degree turn over two 1 m segments: kappa = (pi/2) / 1.
  double p0[2] = {0.0, 0.0}, p1[2] = {1.0, 0.0}, p2[2] = {1.0, 1.0};
  const double* params[] = {p0, p1, p2};
  double r = 0.0;
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_NEAR(0.5 * r * r, 0.3 * std::pow(kPi / 2.0 - 0.6, 2), 1e-12);
  double straight[2] = {2.0, 0.0};
  const double* params2[] = {p0, p1, straight};
  ASSERT_TRUE(cost.Evaluate(params2, &r, nullptr));
  EXPECT_EQ(r, 0.0);
}

// The curvature cost skips the turn angle's atan2 where a bound shows the hinge flat; its
// residual must still be exactly the hinge of the exact angle, and its slope zero there, for
// turns on both sides of the threshold and with and without the smoothing band.
TEST(SmootherCosts, CurvatureShortcutKeepsTheExactHinge) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> len(0.05, 0.6), scale(0.8, 1.2), heading(-kPi, kPi), sign(-1.0, 1.0);
  int flat = 0, active = 0;
  // kappa_max 0.6 keeps the turns below 0.5 rad; 6.0 takes them past 90 degrees, where the
  // tangent bound no longer applies; a margin at or above kappa_max leaves no flat part to skip.
  for (const auto& [kappa_max, margin] : {std::pair{0.6, 0.0}, std::pair{0.6, 0.012}, std::pair{6.0, 0.12},
                                          std::pair{0.6, 0.6}, std::pair{0.6, -0.05}}) {
    const si::CurvatureCost cost(0.3, kappa_max, margin);
    for (int k = 0; k < 4000; ++k) {
      const double lu = len(rng), lv = len(rng), a = heading(rng);
      // Turn angles around the hinge's flat edge, (kappa_max - margin) * mean length (kappa_max
      // itself where the band is wider than kappa_max or negative), below pi.
      const double edge = margin > 0.0 && margin < kappa_max ? kappa_max - margin : kappa_max;
      const double turn = (sign(rng) < 0.0 ? -1.0 : 1.0) * std::min(3.1, scale(rng) * edge * 0.5 * (lu + lv));
      double p0[2] = {0.3, -0.2};
      double p1[2] = {p0[0] + lu * std::cos(a), p0[1] + lu * std::sin(a)};
      double p2[2] = {p1[0] + lv * std::cos(a + turn), p1[1] + lv * std::sin(a + turn)};
      const double* params[] = {p0, p1, p2};
      double r = 0.0, j0[2], j1[2], j2[2];
      double* jac[] = {j0, j1, j2};
      ASSERT_TRUE(cost.Evaluate(params, &r, jac));
      const Eigen::Vector2d u(p1[0] - p0[0], p1[1] - p0[1]), v(p2[0] - p1[0], p2[1] - p1[1]);
      double slope = 0.0;
      const double hinge =
          si::SmoothHinge(std::abs(si::TurnAngle(u, v)) / (0.5 * (u.norm() + v.norm())) - kappa_max, margin, &slope);
      ASSERT_EQ(r, std::sqrt(2.0 * 0.3) * hinge) << k;
      if (slope == 0.0) {
        ++flat;
        for (const double* j : {j0, j1, j2}) {
          ASSERT_EQ(j[0], 0.0);
          ASSERT_EQ(j[1], 0.0);
        }
      } else {
        ++active;
      }
    }
  }
  EXPECT_GT(flat, 1000);
  EXPECT_GT(active, 1000);
}

TEST(SmootherCosts, EndHeadingJacobianMatchesNumericAtBothEnds) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int active = 0;
  for (bool at_start : {true, false}) {
    const si::EndHeadingCost cost(Eigen::Vector2d(1.0, 2.0), 0.4, at_start, 0.3, 0.6);
    for (int k = 0; k < 100; ++k) {
      double p[2] = {1.0 + (at_start ? 0.6 : -0.6) + 0.4 * u(rng), 2.0 + 0.6 * u(rng)};
      const Eigen::Vector2d chord = at_start ? Eigen::Vector2d(p[0] - 1.0, p[1] - 2.0)
                                             : Eigen::Vector2d(1.0 - p[0], 2.0 - p[1]);
      const double kappa = si::EndCurvature(0.4, chord);
      if (std::abs(kappa - 0.6) < 0.05 || chord.norm() < 0.05) continue;
      active += kappa > 0.6;
      ExpectJacobiansMatch(cost, {p});
    }
  }
  EXPECT_GT(active, 30);
}

TEST(SmootherCosts, EndCurvatureOfAnArcIsItsCurvature) {
  // A chord of an arc of radius 2 leaves the tangent at half the arc angle.
  const double radius = 2.0, angle = 0.5;
  const Eigen::Vector2d chord(radius * std::sin(angle), radius * (1.0 - std::cos(angle)));
  // (chord / arc = sin(a/2) / (a/2), 1 % short at a = 0.5 rad)
  EXPECT_NEAR(si::EndCurvature(0.0, chord), 1.0 / radius, 0.02 / radius);
}

TEST(SmootherCosts, PathJacobianMatchesNumeric) {
  const si::PathCost cost(0.2);
  double p0[2] = {0.0, 0.1}, p1[2] = {0.4, -0.2}, p2[2] = {1.1, 0.3};
  ExpectJacobiansMatch(cost, {p0, p1, p2});
  const double* params[] = {p0, p1, p2};
  double r[2];
  ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
  const double dx = 0.0 - 0.8 + 1.1, dy = 0.1 + 0.4 + 0.3;
  EXPECT_NEAR(0.5 * (r[0] * r[0] + r[1] * r[1]), 0.2 * (dx * dx + dy * dy), 1e-12);
}

TEST(SmootherCosts, PointCostJacobianMatchesNumericAndStacksTheTerms) {
  CorridorWorld world;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (bool squared : {true, false}) {
    const si::PointCost cost(world.voronoi, 0.5, squared, 1e-3, 0.3, 0.6, 0.2);
    const si::ObstacleCost oc(world.voronoi, 0.5, squared, 1e-3);
    const si::CurvatureCost cc(0.3, 0.6);
    const si::PathCost pc(0.2);
    for (int k = 0; k < 40; ++k) {
      double p0[2] = {5.0 + 0.1 * u(rng), 2.5 + 0.1 * u(rng)};
      double p1[2] = {5.5 + 0.1 * u(rng), 2.6 + 0.1 * u(rng)};
      double p2[2] = {6.0 + 0.3 * u(rng), 2.6 + 0.5 * u(rng)};
      const double kappa = si::PointCurvature({p0[0], p0[1]}, {p1[0], p1[1]}, {p2[0], p2[1]});
      if (std::abs(kappa - 0.6) < 0.05) continue;
      ExpectJacobiansMatch(cost, {p0, p1, p2});
      const double* params[] = {p0, p1, p2};
      double r[4], ro, rc, rp[2];
      ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
      ASSERT_TRUE(oc.Evaluate(params + 1, &ro, nullptr));
      ASSERT_TRUE(cc.Evaluate(params, &rc, nullptr));
      ASSERT_TRUE(pc.Evaluate(params, rp, nullptr));
      EXPECT_EQ(r[0], ro);
      EXPECT_EQ(r[1], rc);
      EXPECT_EQ(r[2], rp[0]);
      EXPECT_EQ(r[3], rp[1]);
    }
  }
}

TEST(SmootherCosts, SmootherCostEqualsHalfSumOfSquaredResiduals) {
  CorridorWorld world;
  const Path path = smoother_testing::PathThrough(smoother_testing::ZigZag(2.0, 8.0, 0.5, 3.0, 1.0, 4.0),
                                                  Direction::kForward);
  for (bool squared : {true, false}) {
    Smoother::Options options;
    options.obstacle_term = squared ? SmootherObstacleTerm::kSquaredField : SmootherObstacleTerm::kLinearField;
    const Smoother smoother(options, AckermannModel::Hunter2(), Footprint::Hunter2());
    const double kmax = smoother.max_curvature();
    const double eps = options.obstacle_epsilon;
    const std::size_t n = path.size();
    std::vector<Eigen::Vector2d> p;
    for (const auto& pp : path.poses) p.push_back(pp.pose.position());
    double obstacle = 0.0, curvature = 0.0, smooth = 0.0;
    const si::ObstacleCost oc(world.voronoi, 0.5, squared, eps);
    const si::CurvatureCost cc(0.3, kmax);
    const si::PathCost pc(0.2);
    for (std::size_t i = 0; i < n; ++i) {
      const double* a[] = {p[i].data()};
      double r;
      ASSERT_TRUE(oc.Evaluate(a, &r, nullptr));
      obstacle += 0.5 * r * r - (squared ? 0.0 : 0.5 * eps);
      if (i == 0 || i + 1 == n) continue;
      const double* b[] = {p[i - 1].data(), p[i].data(), p[i + 1].data()};
      ASSERT_TRUE(cc.Evaluate(b, &r, nullptr));
      curvature += 0.5 * r * r;
      double r2[2];
      ASSERT_TRUE(pc.Evaluate(b, r2, nullptr));
      smooth += 0.5 * (r2[0] * r2[0] + r2[1] * r2[1]);
    }
    const si::EndHeadingCost start(p[0], path.poses[0].pose.theta(), true, 0.3, kmax);
    const si::EndHeadingCost goal(p[n - 1], path.poses[n - 1].pose.theta(), false, 0.3, kmax);
    const double* s[] = {p[1].data()};
    const double* g[] = {p[n - 2].data()};
    double r;
    ASSERT_TRUE(start.Evaluate(s, &r, nullptr));
    curvature += 0.5 * r * r;
    ASSERT_TRUE(goal.Evaluate(g, &r, nullptr));
    curvature += 0.5 * r * r;

    const SmootherCost cost = smoother.Cost(path, world.voronoi);
    EXPECT_NEAR(cost.obstacle, obstacle, 1e-9);
    EXPECT_NEAR(cost.curvature, curvature, 1e-9);
    EXPECT_NEAR(cost.path, smooth, 1e-9);
    EXPECT_GT(cost.curvature, 0.0);
    EXPECT_GT(cost.obstacle, 0.0);
  }
}

// The solver's C^1 surrogate of the hinge: exact outside [-margin, margin], continuous with a
// continuous slope at both ends of the band, and never below the exact hinge.
TEST(SmootherCosts, SmoothHingeIsC1AndExactOutsideItsBand) {
  const double m = 0.012;
  double slope = 0.0;
  EXPECT_EQ(si::SmoothHinge(-0.5, m, &slope), 0.0);
  EXPECT_EQ(slope, 0.0);
  EXPECT_EQ(si::SmoothHinge(0.3, m, &slope), 0.3);
  EXPECT_EQ(slope, 1.0);
  EXPECT_EQ(si::SmoothHinge(0.3, 0.0, &slope), 0.3);
  EXPECT_EQ(si::SmoothHinge(-1e-9, 0.0, &slope), 0.0);
  for (double edge : {-m, m}) {
    double s_in = 0.0, s_out = 0.0;
    const double inside = si::SmoothHinge(edge * (1.0 - 1e-9), m, &s_in);
    const double outside = si::SmoothHinge(edge * (1.0 + 1e-9), m, &s_out);
    EXPECT_NEAR(inside, outside, 1e-9);
    EXPECT_NEAR(s_in, s_out, 1e-6);
  }
  for (double e = -2.0 * m; e <= 2.0 * m; e += m / 16.0) {
    const double h = si::SmoothHinge(e, m, &slope);
    EXPECT_GE(h, std::max(0.0, e) - 1e-15) << e;
    double sp = 0.0, sm = 0.0;
    const double numeric = (si::SmoothHinge(e + 1e-7, m, &sp) - si::SmoothHinge(e - 1e-7, m, &sm)) / 2e-7;
    EXPECT_NEAR(slope, numeric, 1e-5) << e;  // at the band edges h / (8 m) ~ 1e-6
  }
}

TEST(SmootherCosts, SmoothedCurvatureJacobiansMatchNumericInsideTheBand) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double margin = 0.2;  // wide, so that many samples fall inside the band
  const si::CurvatureCost cost(0.3, 0.6, margin);
  const si::EndHeadingCost end(Eigen::Vector2d(1.0, 2.0), 0.4, true, 0.3, 0.6, margin);
  int in_band = 0;
  for (int k = 0; k < 200; ++k) {
    double p0[2] = {0.0 + 0.1 * u(rng), 0.0 + 0.1 * u(rng)};
    double p1[2] = {0.5 + 0.1 * u(rng), 0.0 + 0.1 * u(rng)};
    double p2[2] = {1.0 + 0.3 * u(rng), 0.5 * u(rng)};
    const double e = si::PointCurvature({p0[0], p0[1]}, {p1[0], p1[1]}, {p2[0], p2[1]}) - 0.6;
    if (std::abs(std::abs(e) - margin) < 0.02) continue;  // the band's edges (C^1, not C^2)
    in_band += std::abs(e) < margin;
    ExpectJacobiansMatch(cost, {p0, p1, p2});
    double q[2] = {1.6 + 0.4 * u(rng), 2.0 + 0.6 * u(rng)};
    const double ee = si::EndCurvature(0.4, Eigen::Vector2d(q[0] - 1.0, q[1] - 2.0)) - 0.6;
    if (std::abs(std::abs(ee) - margin) > 0.02) ExpectJacobiansMatch(end, {q});
  }
  EXPECT_GT(in_band, 10);
}

// The solver's residual blocks over blocks of two points: the same residuals as PointCost and
// EndHeadingCost at every point they cover, in order, and Jacobians that match central differences
// in every column, including the zero columns of the points a term does not read.
TEST(SmootherCosts, GroupedPointCostStacksThePointTermsOverBlocksOfPoints) {
  CorridorWorld world;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const si::PointCost point(world.voronoi, 0.5, true, 1e-3, 0.3, 0.6, 0.2);
  const Eigen::Vector2d q0(5.0, 2.5), q5(7.5, 2.9);
  const si::EndHeadingCost start(q0, 0.1, true, 0.3, 0.6);
  const si::EndHeadingCost goal(q5, 0.2, false, 0.3, 0.6);
  // Six points q0, p1 .. p4, q5; block a = (p1, p2), block b = (p3, p4). Point i reads i - 1,
  // i, i + 1: point 1 reads q0 and a, points 2 and 3 read a and b, point 4 reads b and q5.
  auto slot = [](int block, int offset) {
    si::PointSlot s;
    s.block = block;
    s.offset = offset;
    return s;
  };
  auto fixed = [](const Eigen::Vector2d& q) {
    si::PointSlot s;
    s.fixed = q;
    return s;
  };
  si::PointGroup first, middle, last;
  first.num_points = 1;
  first.points[0].slots = {fixed(q0), slot(0, 0), slot(0, 1)};
  first.points[0].start_heading = true;
  first.num_blocks = 1;
  first.block_sizes = {4, 0};
  middle.num_points = 2;
  middle.points[0].slots = {slot(0, 0), slot(0, 1), slot(1, 0)};
  middle.points[1].slots = {slot(0, 1), slot(1, 0), slot(1, 1)};
  middle.num_blocks = 2;
  middle.block_sizes = {4, 4};
  last.num_points = 1;
  last.points[0].slots = {slot(0, 0), slot(0, 1), fixed(q5)};
  last.points[0].end_heading = true;
  last.num_blocks = 1;
  last.block_sizes = {4, 0};
  const si::GroupedPointCost first_cost(point, first, start, goal);
  const si::GroupedPointCost middle_cost(point, middle, start, goal);
  const si::GroupedPointCost last_cost(point, last, start, goal);
  ASSERT_EQ(first_cost.num_residuals(), 5);
  ASSERT_EQ(middle_cost.num_residuals(), 8);
  ASSERT_EQ(last_cost.num_residuals(), 5);
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    double a[4] = {5.5 + 0.1 * u(rng), 2.6 + 0.1 * u(rng), 6.0 + 0.1 * u(rng), 2.7 + 0.1 * u(rng)};
    double b[4] = {6.5 + 0.1 * u(rng), 2.8 + 0.1 * u(rng), 7.0 + 0.1 * u(rng), 2.8 + 0.1 * u(rng)};
    const std::vector<Eigen::Vector2d> p = {q0, {a[0], a[1]}, {a[2], a[3]}, {b[0], b[1]}, {b[2], b[3]}, q5};
    bool near_kink = std::abs(si::EndCurvature(0.1, p[1] - p[0]) - 0.6) < 0.05 ||
                     std::abs(si::EndCurvature(0.2, p[5] - p[4]) - 0.6) < 0.05;
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
      near_kink = near_kink || std::abs(si::PointCurvature(p[i - 1], p[i], p[i + 1]) - 0.6) < 0.05;
    if (near_kink) continue;
    ++checked;
    ExpectJacobiansMatch(first_cost, {a});
    ExpectJacobiansMatch(middle_cost, {a, b});
    ExpectJacobiansMatch(last_cost, {b});
    // The residuals against the point terms evaluated directly.
    std::vector<double> expected;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      const double* params[] = {p[i - 1].data(), p[i].data(), p[i + 1].data()};
      double r[4];
      ASSERT_TRUE(point.Evaluate(params, r, nullptr));
      expected.insert(expected.end(), r, r + 4);
      double h;
      if (i == 1) {
        ASSERT_TRUE(start.Evaluate(params + 1, &h, nullptr));
        expected.push_back(h);
      }
      if (i + 2 == p.size()) {
        ASSERT_TRUE(goal.Evaluate(params + 1, &h, nullptr));
        expected.push_back(h);
      }
    }
    std::vector<double> r(18);
    const double* pa[] = {a};
    const double* pab[] = {a, b};
    const double* pb[] = {b};
    ASSERT_TRUE(first_cost.Evaluate(pa, r.data(), nullptr));
    ASSERT_TRUE(middle_cost.Evaluate(pab, r.data() + 5, nullptr));
    ASSERT_TRUE(last_cost.Evaluate(pb, r.data() + 13, nullptr));
    ASSERT_EQ(expected.size(), r.size());
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], expected[i]) << "residual " << i;
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace rteb
