#include "rteb/core/footprint.hpp"

#include <random>

#include <gtest/gtest.h>

namespace rteb {
namespace {

bool CoveredByCircles(const std::vector<Circle>& circles, const Eigen::Vector2d& p) {
  for (const Circle& c : circles) {
    if ((p - c.center_m).norm() <= c.radius_m + 1e-12) return true;
  }
  return false;
}

TEST(Footprint, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(Footprint().IsValid(&why)) << why;
  EXPECT_TRUE(Footprint::Hunter2().IsValid(&why)) << why;
  EXPECT_NEAR(Footprint::Hunter2().length(), 0.98, 1e-12);
}

TEST(Footprint, InvalidFieldsAreRejected) {
  std::string why;
  EXPECT_FALSE((Footprint{0.1, -0.2, 0.5}).IsValid(&why));
  EXPECT_NE(why.find("length"), std::string::npos);
  EXPECT_FALSE((Footprint{1.0, 0.2, 0.0}).IsValid(&why));
  EXPECT_NE(why.find("width_m"), std::string::npos);
  EXPECT_FALSE((Footprint{std::nan(""), 0.2, 0.5}).IsValid(&why));
}

TEST(Footprint, CoveringCirclesCoverTheRectangle) {
  std::mt19937 rng(3);
  for (const Footprint& fp : {Footprint::Hunter2(), Footprint{3.0, 1.0, 2.0}, Footprint{0.3, 0.3, 0.4}}) {
    for (int n = 1; n <= 8; ++n) {
      const auto circles = fp.CoveringCircles(n);
      ASSERT_EQ(circles.size(), static_cast<std::size_t>(n));
      // Corners, edge points and random interior points are all covered.
      for (const auto& c : fp.Corners()) EXPECT_TRUE(CoveredByCircles(circles, c));
      std::uniform_real_distribution<double> ux(-fp.rear_m, fp.front_m), uy(-fp.width_m / 2, fp.width_m / 2);
      for (int i = 0; i < 2000; ++i) {
        const Eigen::Vector2d p(ux(rng), uy(rng));
        EXPECT_TRUE(CoveredByCircles(circles, p)) << "n=" << n << " p=" << p.transpose();
      }
      for (int i = 0; i <= 100; ++i) {
        const double x = -fp.rear_m + fp.length() * i / 100.0;
        EXPECT_TRUE(CoveredByCircles(circles, {x, fp.width_m / 2}));
        EXPECT_TRUE(CoveredByCircles(circles, {x, -fp.width_m / 2}));
      }
    }
  }
  EXPECT_THROW(Footprint().CoveringCircles(0), std::invalid_argument);
}

TEST(Footprint, MoreCirclesHugTighter) {
  const Footprint fp = Footprint::Hunter2();
  double last = 1e9;
  for (int n = 1; n <= 6; ++n) {
    const double r = fp.CoveringCircles(n)[0].radius_m;
    EXPECT_LT(r, last);
    EXPECT_GT(r, fp.width_m / 2);
    last = r;
  }
  const int n = fp.CirclesForExcess(0.05);
  EXPECT_LE(fp.CoveringCircles(n)[0].radius_m, fp.width_m / 2 + 0.05 + 1e-9);
  if (n > 1) {
    EXPECT_GT(fp.CoveringCircles(n - 1)[0].radius_m, fp.width_m / 2 + 0.05);
  }
}

TEST(Footprint, CornersAtPose) {
  const Footprint fp{2.0, 1.0, 1.0};
  const auto c = fp.Corners(Pose2(10.0, 0.0, kPi / 2));
  EXPECT_NEAR(c[0].x(), 10.5, 1e-12);  // rear-right: (-1, -0.5) rotated by 90 degrees
  EXPECT_NEAR(c[0].y(), -1.0, 1e-12);
  EXPECT_NEAR(c[2].x(), 9.5, 1e-12);  // front-left: (2, 0.5)
  EXPECT_NEAR(c[2].y(), 2.0, 1e-12);
  EXPECT_TRUE(fp.Contains({1.9, 0.4}));
  EXPECT_FALSE(fp.Contains({2.1, 0.0}));
}

}  // namespace
}  // namespace rteb
