#include "rteb/core/ackermann_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace rteb {
namespace {

TEST(AckermannModel, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(AckermannModel().IsValid(&why)) << why;
  EXPECT_TRUE(AckermannModel::Hunter2().IsValid(&why)) << why;
}

TEST(AckermannModel, Hunter2MatchesDesign) {
  const AckermannModel m = AckermannModel::Hunter2();
  EXPECT_NEAR(m.MinTurningRadius(), 0.65 / std::tan(0.37), 1e-12);
  EXPECT_NEAR(m.MinTurningRadius(), 1.7, 0.05);
  EXPECT_NEAR(m.MaxCurvature() * m.MinTurningRadius(), 1.0, 1e-12);
}

TEST(AckermannModel, SteeringAndCurvatureAreInverse) {
  const AckermannModel m = AckermannModel::Hunter2();
  for (double d = -0.37; d <= 0.37; d += 0.01) {
    EXPECT_NEAR(m.SteeringOfCurvature(m.CurvatureOfSteering(d)), d, 1e-12);
  }
}

TEST(AckermannModel, InvalidFieldsAreNamed) {
  std::string why;
  AckermannModel m;
  m.wheelbase_m = 0.0;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("wheelbase_m"), std::string::npos);
  m = AckermannModel();
  m.max_steering_rad = 1.6;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("max_steering_rad"), std::string::npos);
  m = AckermannModel();
  m.max_speed_mps = std::nan("");
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("max_speed_mps"), std::string::npos);
  m = AckermannModel();
  m.max_reverse_speed_mps = -1.0;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("max_reverse_speed_mps"), std::string::npos);
  m = AckermannModel();
  m.max_accel_mps2 = 0.0;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("max_accel_mps2"), std::string::npos);
  m = AckermannModel();
  m.max_steering_rate_radps = -2.0;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("max_steering_rate_radps"), std::string::npos);
  m.max_reverse_speed_mps = 0.0;  // forbidding reversing is allowed
  m.max_steering_rate_radps = 1.0;
  EXPECT_TRUE(m.IsValid(nullptr));
}

}  // namespace
}  // namespace rteb
