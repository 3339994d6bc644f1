#include "rteb/hybrid_astar/motion_primitives.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/hybrid_astar/arc.hpp"

namespace rteb {
namespace {

TEST(PropagateArc, MatchesThePapersEquations) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-5, 5), ang(-kPi, kPi), steer(-0.5, 0.5), len(-2, 2);
  const double L = 0.65;
  for (int i = 0; i < 1000; ++i) {
    const Pose2 p(pos(rng), pos(rng), ang(rng));
    const double phi = steer(rng), s = len(rng);
    const double k = L / std::tan(phi);  // the paper's k = L / tan(phi)
    const double x = p.x() + k * (std::sin(p.theta() + s / k) - std::sin(p.theta()));
    const double y = p.y() - k * (std::cos(p.theta() + s / k) - std::cos(p.theta()));
    const Pose2 q = PropagateArc(p, std::tan(phi) / L, s);
    EXPECT_NEAR(q.x(), x, 1e-9);
    EXPECT_NEAR(q.y(), y, 1e-9);
    EXPECT_NEAR(AngleDiff(q.theta(), p.theta() + s / k), 0.0, 1e-9);
  }
  // phi = 0: the straight line.
  const Pose2 q = PropagateArc(Pose2(1, 2, 0.5), 0.0, -1.5);
  EXPECT_NEAR(q.x(), 1 - 1.5 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(q.y(), 2 - 1.5 * std::sin(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(q.theta(), 0.5);
  // Tiny curvatures agree with the straight line to first order.
  const Pose2 t = PropagateArc(Pose2(), 1e-12, 2.0);
  EXPECT_NEAR(t.x(), 2.0, 1e-9);
  EXPECT_NEAR(t.y(), 0.0, 1e-9);
}

TEST(MotionPrimitives, SteeringSamplesOfThePaper) {
  const auto s = SteeringSamples(0.37, 0.3);
  const double expected[] = {-1.0, -0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 0.9, 1.0};
  ASSERT_EQ(s.size(), 9u);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(s[i], expected[i] * 0.37, 1e-12);
  // r_s = 1: just -max, 0, +max; r_s = 0.5: the half steps are exact and not repeated.
  EXPECT_EQ(SteeringSamples(0.4, 1.0).size(), 3u);
  EXPECT_EQ(SteeringSamples(0.4, 0.5).size(), 5u);
}

TEST(MotionPrimitives, ArcLengthSamplesOfThePaper) {
  const auto a = ArcLengthSamples(1.0, 0.5);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_DOUBLE_EQ(a[0], 1.0);
  EXPECT_DOUBLE_EQ(a[1], 1.5);
  EXPECT_DOUBLE_EQ(a[2], 2.0);
  const auto b = ArcLengthSamples(0.5, 0.3);  // 0.5, 0.65, 0.8, 0.95, 1.0
  ASSERT_EQ(b.size(), 5u);
  EXPECT_DOUBLE_EQ(b.front(), 0.5);
  EXPECT_DOUBLE_EQ(b.back(), 1.0);
}

TEST(MotionPrimitives, ControlSetIsForwardAndBackward) {
  const AckermannModel m = AckermannModel::Hunter2();
  const auto all = BuildMotionPrimitives(m, 0.3, 0.5, 1.0, true);
  EXPECT_EQ(all.size(), 9u * 3u * 2u);
  int forward = 0;
  for (const MotionPrimitive& p : all) {
    const double a = p.arc_length_m;
    if (a > 0) {
      ++forward;
      EXPECT_GE(a, 1.0 - 1e-12);
      EXPECT_LE(a, 2.0 + 1e-12);
    } else {
      EXPECT_GE(a, -2.0 - 1e-12);
      EXPECT_LE(a, -1.0 + 1e-12);
    }
    EXPECT_LE(std::abs(p.steering_rad), m.max_steering_rad + 1e-12);
    EXPECT_LE(std::abs(p.curvature_per_m), m.MaxCurvature() + 1e-12);
    EXPECT_EQ(p.delta, PropagateArc(Pose2(), p.curvature_per_m, p.arc_length_m));
  }
  EXPECT_EQ(forward, 27);
  EXPECT_EQ(BuildMotionPrimitives(m, 0.3, 0.5, 1.0, false).size(), 27u);
}

}  // namespace
}  // namespace rteb
