// Every cost term's analytic Jacobian against central differences, on random configurations
// where its hinges are active and where they are not.
#include "cost_terms.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "teb_scenarios.hpp"

namespace rteb {
namespace teb_internal {
namespace {

using Blocks = std::vector<std::vector<double>>;

// Evaluates f at `blocks`; returns the residuals and, when `jac` is not null, the Jacobians.
std::vector<double> Eval(const ceres::CostFunction& f, const Blocks& blocks, Blocks* jac) {
  std::vector<const double*> ptrs;
  for (const auto& b : blocks) ptrs.push_back(b.data());
  std::vector<double> r(static_cast<std::size_t>(f.num_residuals()));
  std::vector<double*> jptrs;
  if (jac) {
    jac->clear();
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      jac->emplace_back(blocks[k].size() * r.size(), 0.0);
    }
    for (auto& j : *jac) jptrs.push_back(j.data());
  }
  EXPECT_TRUE(f.Evaluate(ptrs.data(), r.data(), jac ? jptrs.data() : nullptr));
  return r;
}

// Compares the analytic Jacobian with central differences; counts residuals that were non-zero.
void CheckJacobian(const ceres::CostFunction& f, const Blocks& blocks, std::vector<int>* active) {
  Blocks jac;
  const std::vector<double> r = Eval(f, blocks, &jac);
  EXPECT_EQ(r, Eval(f, blocks, nullptr)) << "residuals differ with and without Jacobians";
  active->resize(r.size(), 0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    ASSERT_TRUE(std::isfinite(r[i]));
    if (r[i] != 0.0) ++(*active)[i];
  }
  constexpr double h = 1e-6;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const std::size_t size = blocks[k].size();
    for (std::size_t c = 0; c < size; ++c) {
      Blocks plus = blocks, minus = blocks;
      plus[k][c] += h;
      minus[k][c] -= h;
      const std::vector<double> rp = Eval(f, plus, nullptr), rm = Eval(f, minus, nullptr);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double numeric = (rp[i] - rm[i]) / (2.0 * h);
        const double analytic = jac[k][i * size + c];
        EXPECT_NEAR(analytic, numeric, 1e-4 * std::max(1.0, std::abs(numeric)))
            << "block " << k << " column " << c << " residual " << i;
      }
    }
  }
  // A null block (a constant parameter block in Ceres) must not be written and must not change
  // the other blocks.
  std::vector<const double*> ptrs;
  for (const auto& b : blocks) ptrs.push_back(b.data());
  Blocks jac2;
  for (std::size_t k = 0; k < blocks.size(); ++k) jac2.emplace_back(blocks[k].size() * r.size(), 0.0);
  std::vector<double*> jptrs;
  for (auto& j : jac2) jptrs.push_back(j.data());
  jptrs[0] = nullptr;
  std::vector<double> r2(r.size());
  ASSERT_TRUE(f.Evaluate(ptrs.data(), r2.data(), jptrs.data()));
  for (std::size_t k = 1; k < blocks.size(); ++k) EXPECT_EQ(jac2[k], jac[k]);
}

class CostTermsTest : public ::testing::Test {
 protected:
  std::vector<double> RandomPose(double extent = 1.0) {
    std::uniform_real_distribution<double> u(-extent, extent), t(-3.0, 3.0);
    return {u(rng_), u(rng_), t(rng_)};
  }
  // A pose about `step` metres from `a`, heading near a's, so that segments look like bands.
  std::vector<double> NextPose(const std::vector<double>& a, double step) {
    std::uniform_real_distribution<double> s(-step, 2.0 * step), lat(-0.3 * step, 0.3 * step), dth(-0.8, 0.8);
    const double along = s(rng_), side = lat(rng_);
    return {a[0] + along * std::cos(a[2]) - side * std::sin(a[2]), a[1] + along * std::sin(a[2]) + side * std::cos(a[2]),
            a[2] + dth(rng_)};
  }
  std::vector<double> RandomDt() {
    std::uniform_real_distribution<double> u(0.05, 0.8);
    return {u(rng_)};
  }
  static void ExpectAllActiveSometimes(const std::vector<int>& active) {
    for (std::size_t i = 0; i < active.size(); ++i) EXPECT_GT(active[i], 0) << "residual " << i << " never active";
  }
  std::mt19937 rng_{1234};
};

TEST_F(CostTermsTest, TimeOptimal) {
  TimeOptimalCost f(2.0);
  std::vector<int> active;
  for (int i = 0; i < 20; ++i) CheckJacobian(f, {RandomDt()}, &active);
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, Velocity) {
  VelocityCost f(2.0, 1.0, 0.8, 1.5, 0.3, 0.05);
  std::vector<int> active;
  for (int i = 0; i < 300; ++i) {
    const auto a = RandomPose();
    CheckJacobian(f, {a, NextPose(a, 0.4), RandomDt()}, &active);
  }
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, VelocityNoReverse) {
  VelocityCost f(2.0, 1.0, 0.0, 1.5, 0.3, 0.05);
  std::vector<int> active;
  for (int i = 0; i < 200; ++i) {
    const auto a = RandomPose();
    CheckJacobian(f, {a, NextPose(a, 0.4), RandomDt()}, &active);
  }
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, Acceleration) {
  AccelerationCost f(1.0, 1.0, 1.0, 0.5, 0.05);
  std::vector<int> active;
  for (int i = 0; i < 300; ++i) {
    const auto a = RandomPose();
    const auto b = NextPose(a, 0.4);
    CheckJacobian(f, {a, b, NextPose(b, 0.4), RandomDt(), RandomDt()}, &active);
  }
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, BoundaryAcceleration) {
  CostContext ctx;
  ctx.start_v = 0.7;
  ctx.start_omega = -0.1;
  ctx.goal_v = -0.2;
  ctx.goal_omega = 0.05;
  for (bool at_start : {true, false}) {
    BoundaryAccelerationCost f(at_start, &ctx, 1.0, 1.0, 1.0, 0.5, 0.05);
    std::vector<int> active;
    for (int i = 0; i < 200; ++i) {
      const auto a = RandomPose();
      CheckJacobian(f, {a, NextPose(a, 0.4), RandomDt()}, &active);
    }
    ExpectAllActiveSometimes(active);
  }
}

TEST_F(CostTermsTest, Kinematics) {
  KinematicsCost f(1000.0, 10.0, 1.7);
  std::vector<int> active;
  for (int i = 0; i < 300; ++i) {
    const auto a = RandomPose();
    CheckJacobian(f, {a, NextPose(a, 0.4)}, &active);
  }
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, KinematicsZeroOnCommonArc) {
  // Two poses on a circle of radius 2 m, tangent to it: no non-holonomic error, and no turning
  // radius error above rho_min = 1.7 m; below (rho_min = 2.5 m) the error is 2.5 - 2 m.
  const double radius = 2.0, angle = 0.4;
  const std::vector<double> a = {0.0, 0.0, 0.0};
  const std::vector<double> b = {radius * std::sin(angle), radius * (1.0 - std::cos(angle)), angle};
  const auto r = Eval(KinematicsCost(1.0, 1.0, 1.7), {a, b}, nullptr);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_EQ(r[1], 0.0);
  const auto r2 = Eval(KinematicsCost(1.0, 1.0, 2.5), {a, b}, nullptr);
  EXPECT_NEAR(r2[1], 2.5 - radius, 1e-9);
}

TEST_F(CostTermsTest, ForwardDrive) {
  ForwardDriveCost f(1000.0);
  std::vector<int> active;
  for (int i = 0; i < 200; ++i) {
    const auto a = RandomPose();
    CheckJacobian(f, {a, NextPose(a, 0.4)}, &active);
  }
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, Obstacle) {
  const teb_test::DiscField field({{Eigen::Vector2d(0.5, 0.2), 0.4}, {Eigen::Vector2d(-1.5, 0.8), 0.6}});
  CostContext ctx;
  ctx.clearance = &field;
  ctx.obstacle_weight_scale = 4.0;
  const auto circles = Footprint::Hunter2().CoveringCircles(3);
  ObstacleCost f(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05);
  EXPECT_EQ(f.num_residuals(), 4);  // one row per circle and the correction row
  std::vector<int> active;
  for (int i = 0; i < 300; ++i) CheckJacobian(f, {RandomPose(2.5)}, &active);
  ExpectAllActiveSometimes(active);
}

TEST_F(CostTermsTest, ObstacleValue) {
  // One circle of radius 0.4 m at the rear axle, 0.3 m clearance: TEB's residuals sqrt(50 * 2) *
  // (0.5 + 0.05 - 0.3) and sqrt(0.1) * (0.6 - 0.3) folded into one row and the correction row.
  const teb_test::DiscField field({{Eigen::Vector2d(1.0, 0.0), 0.3}});
  CostContext ctx;
  ctx.clearance = &field;
  ctx.obstacle_weight_scale = 2.0;
  Circle c;
  c.radius_m = 0.4;
  ObstacleCost f(&ctx, {c}, 50.0, 0.1, 0.5, 0.6, 0.05);
  const auto r = Eval(f, {{0.0, 0.0, 1.0}}, nullptr);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], (100.0 * 0.25 + 0.1 * 0.3) / std::sqrt(100.1), 1e-12);
  EXPECT_NEAR(r[0] * r[0] + r[1] * r[1], 100.0 * 0.25 * 0.25 + 0.1 * 0.3 * 0.3, 1e-12);
}

// The context's margin scale acts as if the costs had been built with scaled margins.
TEST_F(CostTermsTest, MarginScaleEqualsScaledMargins) {
  const teb_test::DiscField field({{Eigen::Vector2d(0.5, 0.2), 0.4}, {Eigen::Vector2d(-1.5, 0.8), 0.6}});
  CostContext scaled, plain;
  scaled.clearance = plain.clearance = &field;
  scaled.obstacle_margin_scale = 0.4;
  const auto circles = Footprint::Hunter2().CoveringCircles(3);
  const ObstacleCost a(&scaled, circles, 50.0, 0.1, 0.5, 0.6, 0.05);
  const ObstacleCost b(&plain, circles, 50.0, 0.1, 0.4 * 0.5, 0.4 * 0.6, 0.05);
  const SegmentObstacleCost sa(&scaled, circles, 2, 50.0, 0.1, 0.5, 0.6, 0.05);
  const SegmentObstacleCost sb(&plain, circles, 2, 50.0, 0.1, 0.4 * 0.5, 0.4 * 0.6, 0.05);
  int differs_from_full = 0;
  const ObstacleCost full(&plain, circles, 50.0, 0.1, 0.5, 0.6, 0.05);
  for (int i = 0; i < 200; ++i) {
    const auto p = RandomPose(2.5), q = NextPose(p, 0.5);
    Blocks ja, jb;
    EXPECT_EQ(Eval(a, {p}, &ja), Eval(b, {p}, &jb));
    EXPECT_EQ(ja, jb);
    EXPECT_EQ(Eval(sa, {p, q}, &ja), Eval(sb, {p, q}, &jb));
    EXPECT_EQ(ja, jb);
    if (Eval(a, {p}, nullptr) != Eval(full, {p}, nullptr)) ++differs_from_full;
  }
  EXPECT_GT(differs_from_full, 0);  // the scale does change the cost
}

// One folded row per circle (FoldedObstacleRow) carries the cost, the gradient and the
// Gauss-Newton matrix of TEB's two rows (obstacle and inflation), whichever hinges are active.
TEST(FoldedObstacleRow, SameCostGradientAndGaussNewtonAsTwoRows) {
  struct Case {
    double w_obs, w_infl, min_dist, infl_dist, eps;
  };
  const Case cases[] = {{50.0, 0.1, 0.5, 0.6, 0.05}, {400.0, 0.1, 0.5, 0.6, 0.05}, {50.0, 0.0, 0.5, 0.6, 0.05},
                        {0.0, 0.1, 0.5, 0.6, 0.05},  {50.0, 2.0, 0.5, 0.5, 0.05},  {50.0, 0.1, 0.3, 1.0, 0.0}};
  for (const Case& c : cases) {
    for (double d = -0.2; d < 1.2; d += 0.0123) {
      const Hinge ho = BoundFromBelow(d, c.min_dist, c.eps), hi = BoundFromBelow(d, c.infl_dist, 0.0);
      const double ro = std::sqrt(c.w_obs) * ho.value, ri = std::sqrt(c.w_infl) * hi.value;
      const double so = std::sqrt(c.w_obs) * ho.slope, si = std::sqrt(c.w_infl) * hi.slope;
      const ObstacleRow row = FoldedObstacleRow(d, c.w_obs, c.w_infl, c.min_dist, c.infl_dist, c.eps);
      const double tol = 1e-12 * (1.0 + c.w_obs + c.w_infl);
      EXPECT_GE(row.correction, 0.0);
      EXPECT_NEAR(0.5 * row.residual * row.residual + row.correction, 0.5 * (ro * ro + ri * ri), tol) << "d " << d;
      EXPECT_NEAR(row.slope * row.residual, so * ro + si * ri, tol) << "d " << d;  // J^T r
      EXPECT_NEAR(row.slope * row.slope, so * so + si * si, tol) << "d " << d;     // J^T J
    }
  }
}

TEST_F(CostTermsTest, SegmentObstacle) {
  const teb_test::DiscField field({{Eigen::Vector2d(0.3, -0.2), 0.5}, {Eigen::Vector2d(-1.2, 1.0), 0.3}});
  CostContext ctx;
  ctx.clearance = &field;
  const auto circles = Footprint::Hunter2().CoveringCircles(2);
  SegmentObstacleCost f(&ctx, circles, 2, 50.0, 0.1, 0.5, 0.6, 0.05);
  EXPECT_EQ(f.num_residuals(), 5);  // 2 samples x 2 circles and the correction row
  std::vector<int> active;
  for (int i = 0; i < 300; ++i) {
    const auto a = RandomPose(2.5);
    CheckJacobian(f, {a, NextPose(a, 0.5)}, &active);
  }
  ExpectAllActiveSometimes(active);
}

// A stack adds the correction rows of its compact terms into one row: the same cost as the
// terms on their own, and the same rows and Jacobians otherwise.
TEST_F(CostTermsTest, StackedCorrectionRowKeepsTheCost) {
  const teb_test::DiscField field({{Eigen::Vector2d(0.3, -0.2), 0.5}, {Eigen::Vector2d(-1.2, 1.0), 0.3}});
  CostContext ctx;
  ctx.clearance = &field;
  ctx.obstacle_weight_scale = 2.0;
  const auto circles = Footprint::Hunter2().CoveringCircles(3);
  const SegmentObstacleCost seg(&ctx, circles, 1, 50.0, 0.1, 0.5, 0.6, 0.05);
  const ObstacleCost obs(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05);
  StackedCost stack({3, 3});
  stack.Add(new SegmentObstacleCost(&ctx, circles, 1, 50.0, 0.1, 0.5, 0.6, 0.05), {0, 1});
  stack.Add(new ObstacleCost(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05), {1});
  ASSERT_EQ(stack.num_residuals(), 3 + 3 + 1);
  auto half_sq = [](const std::vector<double>& r, std::size_t n) {
    double c = 0.0;
    for (std::size_t i = 0; i < n; ++i) c += 0.5 * r[i] * r[i];
    return c;
  };
  int corrected = 0;
  for (int i = 0; i < 300; ++i) {
    const auto a = RandomPose(2.5), b = NextPose(a, 0.4);
    Blocks js, jo, jst;
    const auto rs = Eval(seg, {a, b}, &js), ro = Eval(obs, {b}, &jo), rst = Eval(stack, {a, b}, &jst);
    EXPECT_NEAR(half_sq(rst, rst.size()), half_sq(rs, rs.size()) + half_sq(ro, ro.size()), 1e-9) << "case " << i;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(rst[k], rs[k]);
      EXPECT_EQ(rst[3 + k], ro[k]);
      for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_EQ(jst[0][3 * k + c], js[0][3 * k + c]);
        EXPECT_EQ(jst[1][3 * k + c], js[1][3 * k + c]);
        EXPECT_EQ(jst[0][3 * (3 + k) + c], 0.0);
        EXPECT_EQ(jst[1][3 * (3 + k) + c], jo[0][3 * k + c]);
      }
    }
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(jst[0][18 + c], 0.0);  // the correction row
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(jst[1][18 + c], 0.0);
    corrected += rst[6] > 0.0;
  }
  EXPECT_GT(corrected, 0);
}

TEST_F(CostTermsTest, ViaPointAndShortestPath) {
  ViaPointCost via(1.0, 0.3, -0.4);
  ShortestPathCost sp(0.5);
  std::vector<int> active_via, active_sp;
  for (int i = 0; i < 50; ++i) {
    const auto a = RandomPose();
    CheckJacobian(via, {a}, &active_via);
    CheckJacobian(sp, {a, NextPose(a, 0.4)}, &active_sp);
  }
  ExpectAllActiveSometimes(active_via);
  ExpectAllActiveSometimes(active_sp);
}

// The remembered clearances (ClearanceMemo) only ever skip queries whose hinges would be
// inactive or whose point they hold exactly: along a walk of small steps (as a line search makes)
// a term that remembers gives exactly the residuals and Jacobians of a fresh term at every step,
// also when a point repeats, and a new field generation forgets what the old field said.
TEST_F(CostTermsTest, ObstacleMemoChangesNothing) {
  const teb_test::DiscField field({{Eigen::Vector2d(0.5, 0.2), 0.4}, {Eigen::Vector2d(-1.5, 0.8), 0.6}});
  CostContext ctx;
  ctx.clearance = &field;
  const auto circles = Footprint::Hunter2().CoveringCircles(3);
  ObstacleCost kept(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05);
  SegmentObstacleCost kept_seg(&ctx, circles, 2, 50.0, 0.1, 0.5, 0.6, 0.05);
  std::normal_distribution<double> step(0.0, 0.05);
  std::vector<double> a = RandomPose(3.0), b = NextPose(a, 0.4);
  int active = 0;
  for (int i = 0; i < 2000; ++i) {
    if (i % 100 == 0) {
      a = RandomPose(3.0);
      b = NextPose(a, 0.4);
    }
    for (double& v : a) v += step(rng_);
    for (double& v : b) v += step(rng_);
    const bool with_jacobians = i % 2 == 0;
    Blocks jk, jf;
    const ObstacleCost fresh(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05);
    const auto rk = Eval(kept, {a}, with_jacobians ? &jk : nullptr);
    EXPECT_EQ(rk, Eval(fresh, {a}, with_jacobians ? &jf : nullptr)) << "step " << i;
    EXPECT_EQ(jk, jf) << "step " << i;
    const SegmentObstacleCost fresh_seg(&ctx, circles, 2, 50.0, 0.1, 0.5, 0.6, 0.05);
    const auto rs = Eval(kept_seg, {a, b}, with_jacobians ? &jk : nullptr);
    EXPECT_EQ(rs, Eval(fresh_seg, {a, b}, with_jacobians ? &jf : nullptr)) << "step " << i;
    EXPECT_EQ(jk, jf) << "step " << i;
    // The same point again, as Ceres evaluates a line search's last point (cost, then Jacobian):
    // answered from the memo where it holds the point, with the same values.
    if (i % 3 == 0) {
      EXPECT_EQ(Eval(kept, {a}, &jk), Eval(fresh, {a}, &jf)) << "step " << i;
      EXPECT_EQ(jk, jf) << "step " << i;
      EXPECT_EQ(Eval(kept_seg, {a, b}, &jk), Eval(fresh_seg, {a, b}, &jf)) << "step " << i;
      EXPECT_EQ(jk, jf) << "step " << i;
    }
    for (double v : rk) active += v != 0.0;
  }
  EXPECT_GT(active, 0);
  // Another field at the same address: a new generation forgets the old clearances.
  const std::vector<double> pose = {0.0, 0.0, 0.0};
  const teb_test::DiscField far({{Eigen::Vector2d(8.0, 0.0), 0.5}});
  const teb_test::DiscField near({{Eigen::Vector2d(1.2, 0.0), 0.3}});
  ctx.clearance = &far;
  for (double v : Eval(kept, {pose}, nullptr)) EXPECT_EQ(v, 0.0);
  ctx.clearance = &near;
  ++ctx.field_generation;
  const auto r = Eval(kept, {pose}, nullptr);
  EXPECT_EQ(r, Eval(ObstacleCost(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05), {pose}, nullptr));
  EXPECT_GT(*std::max_element(r.begin(), r.end()), 0.0);
}

// The heading, motion and turn memos shared by the terms of one evaluation change no residual and
// no Jacobian: the same terms with and without memos agree exactly, also when the poses change
// between calls or only some of them do.
TEST_F(CostTermsTest, HeadingAndMotionMemosChangeNothing) {
  CostContext ctx;
  ctx.start_v = 0.4;
  HeadingMemo ha, hb, hc;
  MotionMemo m1, m2;
  TurnMemo turn;
  m1.heading_a = &ha;
  m2.heading_a = &hb;
  m2.turn = &turn;  // segment (b, c), shared with the kinematics term below
  const VelocityCost vel(2.0, 1.0, 0.8, 1.5, 0.3, 0.05), vel_m(2.0, 1.0, 0.8, 1.5, 0.3, 0.05, &m1);
  const AccelerationCost acc(1.0, 1.0, 1.0, 0.5, 0.05), acc_m(1.0, 1.0, 1.0, 0.5, 0.05, &m1, &m2);
  const BoundaryAccelerationCost bnd(true, &ctx, 1.0, 1.0, 1.0, 0.5, 0.05),
      bnd_m(true, &ctx, 1.0, 1.0, 1.0, 0.5, 0.05, &m1);
  const KinematicsCost kin(1000.0, 100.0, 1.6), kin_m(1000.0, 100.0, 1.6, &hb, &hc, &turn);
  const ForwardDriveCost fwd(1e4), fwd_m(1e4, &ha);
  const teb_test::DiscField field({{Eigen::Vector2d(0.5, 0.2), 0.4}});
  ctx.clearance = &field;
  const auto circles = Footprint::Hunter2().CoveringCircles(3);
  const ObstacleCost obs(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05),
      obs_m(&ctx, circles, 50.0, 0.1, 0.5, 0.6, 0.05, &hb);
  const SegmentObstacleCost seg(&ctx, circles, 1, 50.0, 0.1, 0.5, 0.6, 0.05),
      seg_m(&ctx, circles, 1, 50.0, 0.1, 0.5, 0.6, 0.05, &turn);
  std::vector<double> a = RandomPose(), b = NextPose(a, 0.4), c = NextPose(b, 0.4), dt1 = RandomDt(), dt2 = RandomDt();
  std::uniform_int_distribution<int> which(0, 5);
  for (int i = 0; i < 500; ++i) {
    // Change one value (or none), as consecutive evaluations and line-search trials do.
    switch (which(rng_)) {
      case 0: a = RandomPose(); break;
      case 1: b = NextPose(a, 0.4); break;
      case 2: c[2] += 0.1; break;
      case 3: dt1 = RandomDt(); break;
      case 4: b[2] -= 0.05; break;
      default: break;
    }
    for (bool with_jacobians : {true, false}) {
      Blocks j1, j2;
      auto same = [&](const ceres::CostFunction& plain, const ceres::CostFunction& memo, const Blocks& blocks) {
        EXPECT_EQ(Eval(plain, blocks, with_jacobians ? &j1 : nullptr), Eval(memo, blocks, with_jacobians ? &j2 : nullptr))
            << "call " << i;
        EXPECT_EQ(j1, j2) << "call " << i;
      };
      same(vel, vel_m, {a, b, dt1});
      same(acc, acc_m, {a, b, c, dt1, dt2});
      same(bnd, bnd_m, {a, b, dt1});
      same(kin, kin_m, {b, c});
      same(fwd, fwd_m, {a, b});
      same(obs, obs_m, {b});
      same(seg, seg_m, {b, c});
    }
  }
}

TEST(Hinge, Bounds) {
  EXPECT_EQ(BoundToInterval(0.5, -1.0, 1.0, 0.1).value, 0.0);
  EXPECT_NEAR(BoundToInterval(1.0, -1.0, 1.0, 0.1).value, 0.1, 1e-12);
  EXPECT_NEAR(BoundToInterval(-1.2, -1.0, 1.0, 0.1).value, 0.3, 1e-12);
  EXPECT_EQ(BoundToInterval(-1.2, -1.0, 1.0, 0.1).slope, -1.0);
  // [0, hi]: the margin does not push the lower bound above zero.
  EXPECT_EQ(BoundToInterval(0.01, 0.0, 1.5, 0.05).value, 0.0);
  EXPECT_NEAR(BoundToInterval(-0.2, 0.0, 1.5, 0.05).value, 0.2, 1e-12);
  EXPECT_NEAR(BoundFromBelow(0.3, 0.5, 0.05).value, 0.25, 1e-12);
  EXPECT_EQ(BoundFromBelow(0.56, 0.5, 0.05).value, 0.0);
}

}  // namespace
}  // namespace teb_internal
}  // namespace rteb
