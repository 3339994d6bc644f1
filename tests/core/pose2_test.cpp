#include "rteb/core/pose2.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace rteb {
namespace {

TEST(WrapAngle, StaysInHalfOpenInterval) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = any(rng);
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, kTwoPi), 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(3 * kPi), kPi);
  EXPECT_TRUE(std::isnan(WrapAngle(std::nan(""))));
}

// The in-range and one-turn shortcuts return exactly what the remainder formula gives, also next
// to +-pi and +-3 pi.
TEST(WrapAngle, EqualsTheRemainderFormulaBitForBit) {
  auto by_remainder = [](double a) {
    double w = std::remainder(a, kTwoPi);
    if (w <= -kPi) w += kTwoPi;
    return w;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> near(-3.5, 3.5), one_turn(-10.0, 10.0), far(-50.0, 50.0);
  for (int i = 0; i < 20000; ++i) {
    const double a = i % 3 == 0 ? near(rng) : i % 3 == 1 ? one_turn(rng) : far(rng);
    EXPECT_EQ(WrapAngle(a), by_remainder(a)) << a;
  }
  for (double edge : {kPi, -kPi, 0.0, -0.0, kTwoPi, -kTwoPi, 3.0 * kPi, -3.0 * kPi}) {
    for (double a : {edge, std::nextafter(edge, 10.0), std::nextafter(edge, -10.0)})
      EXPECT_EQ(WrapAngle(a), by_remainder(a)) << a;
  }
  EXPECT_TRUE(std::signbit(WrapAngle(-0.0)));
}

TEST(AngleDiff, IsShortestSignedRotation) {
  EXPECT_NEAR(AngleDiff(0.1, -0.1), 0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(-kPi + 0.1, kPi - 0.1), 0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
}

TEST(Pose2, ConstructorAndSetterWrapHeading) {
  Pose2 p(1.0, 2.0, 3 * kPi / 2);
  EXPECT_NEAR(p.theta(), -kPi / 2, 1e-12);
  p.set_theta(-5 * kPi);
  EXPECT_NEAR(p.theta(), kPi, 1e-12);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 p(u(rng), u(rng), u(rng));
    const Pose2 id = p * p.Inverse();
    EXPECT_NEAR(id.x(), 0.0, 1e-9);
    EXPECT_NEAR(id.y(), 0.0, 1e-9);
    EXPECT_NEAR(id.theta(), 0.0, 1e-9);
    const Pose2 id2 = p.Inverse() * p;
    EXPECT_NEAR(id2.x(), 0.0, 1e-9);
    EXPECT_NEAR(id2.y(), 0.0, 1e-9);
  }
}

TEST(Pose2, ComposeIsAssociativeAndMatchesTransform) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 500; ++i) {
    const Pose2 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Pose2 l = (a * b) * c, r = a * (b * c);
    EXPECT_NEAR(l.x(), r.x(), 1e-9);
    EXPECT_NEAR(l.y(), r.y(), 1e-9);
    EXPECT_NEAR(AngleDiff(l.theta(), r.theta()), 0.0, 1e-9);
    const Eigen::Vector2d q(u(rng), u(rng));
    EXPECT_NEAR(((a * b).Transform(q) - a.Transform(b.Transform(q))).norm(), 0.0, 1e-9);
    EXPECT_NEAR((a.InverseTransform(a.Transform(q)) - q).norm(), 0.0, 1e-9);
  }
}

TEST(Pose2, TransformKnownValue) {
  const Pose2 p(1.0, 2.0, kPi / 2);
  const Eigen::Vector2d q = p.Transform({1.0, 0.0});
  EXPECT_NEAR(q.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(Distance(Pose2(0, 0, 0), Pose2(3, 4, 1)), 5.0);
}

TEST(Pose2, IsFiniteDetectsNaN) {
  EXPECT_TRUE(Pose2(1, 2, 3).IsFinite());
  EXPECT_FALSE(Pose2(std::nan(""), 0, 0).IsFinite());
  EXPECT_FALSE(Pose2(0, INFINITY, 0).IsFinite());
  EXPECT_FALSE(Pose2(0, 0, std::nan("")).IsFinite());
}

}  // namespace
}  // namespace rteb
