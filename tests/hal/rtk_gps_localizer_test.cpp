#include "rteb/hal/rtk_gps_localizer.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"

namespace rteb::hal {
namespace {

const GeodeticPoint kDatum{52.0, -1.0, 80.0};

/// A GGA whose antenna position is `enu_m` in the ENU frame about kDatum.
NmeaSentence Gga(const Eigen::Vector3d& enu_m, GnssFixQuality quality = GnssFixQuality::kRtkFixed) {
  const LocalEnuFrame frame(kDatum);
  const GeodeticPoint g = frame.EnuToGeodetic(enu_m);
  GgaSentence gga;
  gga.latitude_deg = g.latitude_deg;
  gga.longitude_deg = g.longitude_deg;
  gga.altitude_msl_m = g.height_m - 45.0;
  gga.geoid_separation_m = 45.0;
  gga.fix_quality = quality;
  return NmeaSentence{"GN", gga};
}

NmeaSentence Hdt(double heading_deg) {
  HdtSentence hdt;
  hdt.heading_true_deg = heading_deg;
  return NmeaSentence{"GN", hdt};
}

NmeaSentence Rmc(double course_deg, double speed_mps) {
  RmcSentence rmc;
  rmc.status_valid = true;
  rmc.course_over_ground_deg = course_deg;
  rmc.speed_over_ground_mps = speed_mps;
  rmc.mode = 'R';
  return NmeaSentence{"GN", rmc};
}

NmeaSentence Vtg(double course_deg, double speed_mps) {
  VtgSentence vtg;
  vtg.course_true_deg = course_deg;
  vtg.speed_over_ground_mps = speed_mps;
  return NmeaSentence{"GN", vtg};
}

NmeaSentence Gst(double semi_major, double semi_minor, double orientation_deg) {
  GstSentence gst;
  gst.semi_major_stddev_m = semi_major;
  gst.semi_minor_stddev_m = semi_minor;
  gst.semi_major_orientation_deg = orientation_deg;
  gst.latitude_stddev_m = 0.5;
  gst.longitude_stddev_m = 0.5;
  return NmeaSentence{"GN", gst};
}

void Add(RtkGpsLocalizer* loc, const NmeaSentence& s, double t) {
  const Status st = loc->AddSentence(s, t);
  ASSERT_TRUE(st.ok()) << st.message();
}

TEST(RtkGpsLocalizer, DefaultsAreValidAndBadOptionsThrow) {
  std::string why;
  EXPECT_TRUE(RtkGpsLocalizer::Options().IsValid(&why)) << why;
  EXPECT_EQ(RtkGpsLocalizer::Options().min_fix_quality, GnssFixQuality::kRtkFixed);
  RtkGpsLocalizer::Options bad;
  bad.staleness_timeout_s = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("staleness_timeout_s"), std::string::npos);
  EXPECT_THROW(RtkGpsLocalizer(kDatum, bad), std::invalid_argument);
  bad = RtkGpsLocalizer::Options();
  bad.use_course_over_ground = false;
  bad.use_dual_antenna_heading = false;
  EXPECT_FALSE(bad.IsValid(&why));
  bad = RtkGpsLocalizer::Options();
  bad.antenna_in_base_m.x() = std::nan("");
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_THROW(RtkGpsLocalizer(GeodeticPoint{95.0, 0.0, 0.0}), std::invalid_argument);
}

TEST(RtkGpsLocalizer, NoFixUntilAGgaArrives) {
  RtkGpsLocalizer loc(kDatum);
  LocalizedPose p = loc.GetPose(0.0);
  EXPECT_EQ(p.status, PoseStatus::kNoFix);
  EXPECT_FALSE(p.message.empty());
  Add(&loc, Hdt(90.0), 0.0);
  EXPECT_EQ(loc.GetPose(0.1).status, PoseStatus::kNoFix);
  // A GGA without fix says the quality is too low.
  GgaSentence nofix;
  Add(&loc, NmeaSentence{"GP", nofix}, 0.2);
  p = loc.GetPose(0.2);
  EXPECT_EQ(p.status, PoseStatus::kFixQualityTooLow);
  EXPECT_EQ(p.fix_quality, GnssFixQuality::kInvalid);
}

TEST(RtkGpsLocalizer, PositionAndDualAntennaHeadingInTheMapFrame) {
  RtkGpsLocalizer loc(kDatum);
  Add(&loc, Gga({12.5, -7.25, 1.0}), 1.0);
  Add(&loc, Hdt(45.0), 1.0);  // north-east: ENU yaw +45 deg
  const LocalizedPose p = loc.GetPose(1.05);
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_NEAR(p.pose_in_map.x(), 12.5, 1e-6);
  EXPECT_NEAR(p.pose_in_map.y(), -7.25, 1e-6);
  EXPECT_NEAR(p.pose_in_map.theta(), kPi / 4.0, 1e-12);
  EXPECT_EQ(p.heading_source, HeadingSource::kDualAntenna);
  EXPECT_EQ(p.fix_quality, GnssFixQuality::kRtkFixed);
  EXPECT_NEAR(p.age_s, 0.05, 1e-12);
  EXPECT_TRUE(p.message.empty());
  // Compass 270 (west) is ENU yaw pi; compass 0 (north) is pi/2.
  Add(&loc, Hdt(270.0), 1.1);
  EXPECT_NEAR(std::abs(loc.GetPose(1.1).pose_in_map.theta()), kPi, 1e-12);
  Add(&loc, Hdt(0.0), 1.2);
  EXPECT_NEAR(loc.GetPose(1.2).pose_in_map.theta(), kPi / 2.0, 1e-12);
}

TEST(RtkGpsLocalizer, GatesOnFixQuality) {
  RtkGpsLocalizer strict(kDatum);
  Add(&strict, Hdt(90.0), 0.0);
  Add(&strict, Gga({0, 0, 0}, GnssFixQuality::kRtkFloat), 0.0);
  LocalizedPose p = strict.GetPose(0.0);
  EXPECT_EQ(p.status, PoseStatus::kFixQualityTooLow);
  EXPECT_NE(p.message.find("RTK float"), std::string::npos) << p.message;
  // Back to fixed: accepted at once.
  Add(&strict, Gga({0, 0, 0}, GnssFixQuality::kRtkFixed), 0.2);
  EXPECT_TRUE(strict.GetPose(0.2).ok());
  // A float fix after a fixed one gates immediately, even though the fixed one is not stale.
  Add(&strict, Gga({0, 0, 0}, GnssFixQuality::kRtkFloat), 0.3);
  EXPECT_EQ(strict.GetPose(0.3).status, PoseStatus::kFixQualityTooLow);

  RtkGpsLocalizer::Options lenient;
  lenient.min_fix_quality = GnssFixQuality::kRtkFloat;
  RtkGpsLocalizer loc(kDatum, lenient);
  Add(&loc, Hdt(90.0), 0.0);
  for (const auto& [quality, accepted] : {std::pair{GnssFixQuality::kRtkFixed, true},
                                         std::pair{GnssFixQuality::kRtkFloat, true},
                                         std::pair{GnssFixQuality::kDgps, false},
                                         std::pair{GnssFixQuality::kGps, false},
                                         std::pair{GnssFixQuality::kSimulation, false}}) {
    Add(&loc, Gga({0, 0, 0}, quality), 0.0);
    EXPECT_EQ(loc.GetPose(0.0).ok(), accepted) << ToString(quality);
  }
}

TEST(RtkGpsLocalizer, StalenessTimeout) {
  RtkGpsLocalizer loc(kDatum);  // 0.5 s
  Add(&loc, Gga({1, 2, 0}), 10.0);
  Add(&loc, Hdt(90.0), 10.0);
  EXPECT_TRUE(loc.GetPose(10.5).ok());
  // HDT keeps arriving, positions do not: the pose goes stale.
  Add(&loc, Hdt(90.0), 10.5);
  const LocalizedPose stale = loc.GetPose(10.51);
  EXPECT_EQ(stale.status, PoseStatus::kStale);
  EXPECT_NE(stale.message.find("old"), std::string::npos);
  EXPECT_NEAR(stale.age_s, 0.51, 1e-12);
  Add(&loc, Gga({1, 2, 0}), 11.0);
  EXPECT_TRUE(loc.GetPose(11.0).ok());
}

TEST(RtkGpsLocalizer, RejectsTimeGoingBackwardsAndQueriesBeforeTheData) {
  RtkGpsLocalizer loc(kDatum);
  Add(&loc, Gga({0, 0, 0}), 5.0);
  EXPECT_FALSE(loc.AddSentence(Hdt(10.0), 4.0).ok());
  EXPECT_FALSE(loc.AddSentence(Hdt(10.0), std::nan("")).ok());
  EXPECT_EQ(loc.GetPose(4.9).status, PoseStatus::kInvalidTime);
  EXPECT_EQ(loc.GetPose(std::nan("")).status, PoseStatus::kInvalidTime);
  GgaSentence broken;
  broken.fix_quality = GnssFixQuality::kRtkFixed;  // a fix without a position
  EXPECT_FALSE(loc.AddSentence(NmeaSentence{"GN", broken}, 5.1).ok());
}

TEST(RtkGpsLocalizer, CourseOverGroundAboveTheSpeedThresholdOnly) {
  RtkGpsLocalizer loc(kDatum);  // threshold 0.3 m/s
  Add(&loc, Gga({0, 0, 0}), 0.0);
  Add(&loc, Rmc(180.0, 0.1), 0.0);  // too slow: course unusable
  LocalizedPose p = loc.GetPose(0.0);
  EXPECT_EQ(p.status, PoseStatus::kNoHeading);
  EXPECT_NE(p.message.find("0.1 m/s"), std::string::npos) << p.message;
  Add(&loc, Rmc(180.0, 1.0), 0.1);  // due south: ENU yaw -pi/2
  Add(&loc, Gga({0, 0, 0}), 0.1);
  p = loc.GetPose(0.1);
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_EQ(p.heading_source, HeadingSource::kCourseOverGround);
  EXPECT_NEAR(p.pose_in_map.theta(), -kPi / 2.0, 1e-12);
  // sigma_theta = course_velocity_stddev / speed = 0.05 / 1.0.
  EXPECT_NEAR(std::sqrt(p.covariance(2, 2)), 0.05, 1e-12);
  // VTG works the same.
  Add(&loc, Vtg(90.0, 2.0), 0.2);
  Add(&loc, Gga({0, 0, 0}), 0.2);
  EXPECT_NEAR(loc.GetPose(0.2).pose_in_map.theta(), 0.0, 1e-12);
  // The last usable course is held for heading_timeout_s (1 s) after slowing down, then dropped.
  Add(&loc, Vtg(300.0, 0.0), 0.3);
  Add(&loc, Gga({0, 0, 0}), 1.15);
  EXPECT_TRUE(loc.GetPose(1.15).ok());
  Add(&loc, Gga({0, 0, 0}), 1.25);
  EXPECT_EQ(loc.GetPose(1.25).status, PoseStatus::kNoHeading);
}

TEST(RtkGpsLocalizer, CourseOverGroundWhileReversingPointsBackwards) {
  RtkGpsLocalizer loc(kDatum);
  loc.SetDrivingDirection(Direction::kReverse);
  Add(&loc, Gga({0, 0, 0}), 0.0);
  Add(&loc, Rmc(90.0, 0.8), 0.0);  // moving east while reversing: facing west
  const LocalizedPose p = loc.GetPose(0.0);
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR(std::abs(p.pose_in_map.theta()), kPi, 1e-12);
}

TEST(RtkGpsLocalizer, DualAntennaPreferredOverCourseAndFallsBackWhenItTimesOut) {
  RtkGpsLocalizer loc(kDatum);
  Add(&loc, Hdt(0.0), 0.0);         // yaw pi/2
  Add(&loc, Rmc(90.0, 1.0), 0.5);   // yaw 0, newer
  Add(&loc, Gga({0, 0, 0}), 0.5);
  LocalizedPose p = loc.GetPose(0.5);
  EXPECT_EQ(p.heading_source, HeadingSource::kDualAntenna);
  EXPECT_NEAR(p.pose_in_map.theta(), kPi / 2.0, 1e-12);
  EXPECT_NEAR(std::sqrt(p.covariance(2, 2)), 0.005, 1e-12);
  Add(&loc, Rmc(90.0, 1.0), 1.2);
  Add(&loc, Gga({0, 0, 0}), 1.2);
  p = loc.GetPose(1.2);  // HDT is 1.2 s old > 1 s
  EXPECT_EQ(p.heading_source, HeadingSource::kCourseOverGround);
  EXPECT_NEAR(p.pose_in_map.theta(), 0.0, 1e-12);
  // An empty HDT (receiver without heading) changes nothing.
  Add(&loc, NmeaSentence{"GN", HdtSentence{}}, 1.3);
  EXPECT_EQ(loc.GetPose(1.3).heading_source, HeadingSource::kCourseOverGround);
  // With the dual antenna disabled, HDT is ignored.
  RtkGpsLocalizer::Options cog_only;
  cog_only.use_dual_antenna_heading = false;
  RtkGpsLocalizer other(kDatum, cog_only);
  Add(&other, Hdt(0.0), 0.0);
  Add(&other, Gga({0, 0, 0}), 0.0);
  EXPECT_EQ(other.GetPose(0.0).status, PoseStatus::kNoHeading);
}

TEST(RtkGpsLocalizer, DualAntennaMountingOffset) {
  RtkGpsLocalizer::Options o;
  o.dual_antenna_heading_offset_rad = kPi / 2.0;  // baseline points to the vehicle's left
  RtkGpsLocalizer loc(kDatum, o);
  Add(&loc, Gga({0, 0, 0}), 0.0);
  Add(&loc, Hdt(0.0), 0.0);  // baseline points north: the vehicle faces east
  EXPECT_NEAR(loc.GetPose(0.0).pose_in_map.theta(), 0.0, 1e-12);
}

TEST(RtkGpsLocalizer, LeverArmIsRemovedWithTheHeading) {
  RtkGpsLocalizer::Options o;
  o.antenna_in_base_m = Eigen::Vector2d(0.8, -0.3);  // ahead of the axle, right of centre
  RtkGpsLocalizer loc(kDatum, o);
  const Pose2 truth(40.0, -25.0, 0.6);
  const Eigen::Vector2d antenna = truth.Transform(o.antenna_in_base_m);
  Add(&loc, Gga({antenna.x(), antenna.y(), 2.0}), 0.0);
  Add(&loc, Hdt(90.0 - 0.6 * 180.0 / kPi), 0.0);
  const LocalizedPose p = loc.GetPose(0.0);
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_NEAR(p.pose_in_map.x(), truth.x(), 1e-6);
  EXPECT_NEAR(p.pose_in_map.y(), truth.y(), 1e-6);
  EXPECT_NEAR(p.pose_in_map.theta(), truth.theta(), 1e-9);
  // Without the lever arm the answer would be 0.85 m off.
  EXPECT_GT((antenna - truth.position()).norm(), 0.8);

  // Covariance coupling: d(axle)/d(theta) by finite differences of the lever-arm removal.
  const double h = 1e-6;
  auto axle_at = [&](double theta) { return Eigen::Vector2d(antenna - Pose2(0, 0, theta).Transform(o.antenna_in_base_m)); };
  const Eigen::Vector2d j = (axle_at(truth.theta() + h) - axle_at(truth.theta() - h)) / (2 * h);
  const double var_theta = 0.005 * 0.005;
  const double var_pos = 0.05 * 0.05;  // fallback: no GST
  EXPECT_FALSE(p.covariance_from_gst);
  EXPECT_NEAR(p.covariance(0, 0), var_pos + j.x() * j.x() * var_theta, 1e-12);
  EXPECT_NEAR(p.covariance(1, 1), var_pos + j.y() * j.y() * var_theta, 1e-12);
  EXPECT_NEAR(p.covariance(0, 1), j.x() * j.y() * var_theta, 1e-12);
  EXPECT_NEAR(p.covariance(0, 2), j.x() * var_theta, 1e-12);
  EXPECT_NEAR(p.covariance(2, 1), j.y() * var_theta, 1e-12);
  EXPECT_LT((p.covariance - p.covariance.transpose()).norm(), 1e-15);
}

TEST(RtkGpsLocalizer, CovarianceFromGstEllipseAndSigmas) {
  RtkGpsLocalizer loc(kDatum);
  Add(&loc, Gga({0, 0, 0}), 0.0);
  Add(&loc, Hdt(90.0), 0.0);
  Add(&loc, Gst(0.03, 0.01, 90.0), 0.0);  // major axis east
  LocalizedPose p = loc.GetPose(0.0);
  ASSERT_TRUE(p.covariance_from_gst);
  EXPECT_NEAR(p.covariance(0, 0), 0.03 * 0.03, 1e-15);
  EXPECT_NEAR(p.covariance(1, 1), 0.01 * 0.01, 1e-15);
  EXPECT_NEAR(p.covariance(0, 1), 0.0, 1e-15);
  Add(&loc, Gst(0.03, 0.01, 45.0), 0.1);  // major axis north-east: positive correlation
  p = loc.GetPose(0.1);
  EXPECT_NEAR(p.covariance(0, 0), 0.5 * (0.03 * 0.03 + 0.01 * 0.01), 1e-15);
  EXPECT_NEAR(p.covariance(0, 1), 0.5 * (0.03 * 0.03 - 0.01 * 0.01), 1e-15);
  // Only latitude/longitude sigmas: a diagonal covariance.
  GstSentence sigmas;
  sigmas.latitude_stddev_m = 0.02;
  sigmas.longitude_stddev_m = 0.04;
  Add(&loc, NmeaSentence{"GN", sigmas}, 0.2);
  p = loc.GetPose(0.2);
  EXPECT_NEAR(p.covariance(0, 0), 0.04 * 0.04, 1e-15);
  EXPECT_NEAR(p.covariance(1, 1), 0.02 * 0.02, 1e-15);
  // A stale GST falls back.
  Add(&loc, Gga({0, 0, 0}), 0.8);
  Add(&loc, Hdt(90.0), 0.8);
  p = loc.GetPose(0.8);
  EXPECT_FALSE(p.covariance_from_gst);
  EXPECT_NEAR(p.covariance(0, 0), 0.05 * 0.05, 1e-15);
}

TEST(RtkGpsLocalizer, FedFromTheStreamReaderIgnoringBadSentences) {
  // The RTK fixed GGA of the parser tests, with the datum at its own position.
  const GeodeticPoint datum{51.0 + 9.0262317 / 60.0, -(114.0 + 1.8407304 / 60.0), 1097.36 - 17.0};
  RtkGpsLocalizer loc(datum);
  NmeaStreamReader reader;
  const std::string bytes =
      "$GNGGA,092725.00,5109.0262317,N,11401.8407304,W,4,12,0.80,1097.3600,M,-17.000,M,1.0,0000*5C\r\n"
      "$GPHDT,274.07,T*04\r\n"  // bad checksum: ignored
      "$GPHDT,274.07,T*03\r\n";
  for (const auto& r : reader.Feed(bytes)) ASSERT_TRUE(loc.AddParseResult(r, 3.0).ok());
  const LocalizedPose p = loc.GetPose(3.0);
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_NEAR(p.pose_in_map.position().norm(), 0.0, 1e-6);
  EXPECT_NEAR(p.pose_in_map.theta(), WrapAngle(kPi / 2.0 - 274.07 * kPi / 180.0), 1e-12);
  loc.Reset();
  EXPECT_EQ(loc.GetPose(3.0).status, PoseStatus::kNoFix);
}

TEST(RtkGpsLocalizer, AGgaWithoutAPositionEndsTheFixEvenAtTheSameReceiveTime) {
  // A driver stamps every sentence of one read with the same time; a lenient gate (rank 0)
  // lets the positionless GGA's quality through, so only its lack of a position can refuse.
  RtkGpsLocalizer::Options lenient;
  lenient.min_fix_quality = GnssFixQuality::kInvalid;
  RtkGpsLocalizer loc(kDatum, lenient);
  Add(&loc, Gga({1, 2, 0}), 1.0);
  Add(&loc, Hdt(90.0), 1.0);
  ASSERT_TRUE(loc.GetPose(1.0).ok());
  GgaSentence lost;
  lost.fix_quality = GnssFixQuality::kInvalid;
  Add(&loc, NmeaSentence{"GN", lost}, 1.0);
  EXPECT_EQ(loc.GetPose(1.0).status, PoseStatus::kNoFix);
  Add(&loc, Gga({1, 2, 0}), 1.1);
  EXPECT_TRUE(loc.GetPose(1.1).ok());
}

TEST(RtkGpsLocalizer, ResetKeepsTheDrivingDirection) {
  RtkGpsLocalizer loc(kDatum);
  loc.SetDrivingDirection(Direction::kReverse);
  Add(&loc, Gga({0, 0, 0}), 0.0);
  loc.Reset();
  Add(&loc, Gga({0, 0, 0}), 1.0);
  Add(&loc, Rmc(90.0, 0.8), 1.0);  // moving east, still reversing: facing west
  const LocalizedPose p = loc.GetPose(1.0);
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_NEAR(std::abs(p.pose_in_map.theta()), kPi, 1e-12);
}

TEST(RtkGpsLocalizer, StatusNames) {
  EXPECT_STREQ(ToString(PoseStatus::kFixQualityTooLow), "FixQualityTooLow");
  EXPECT_STREQ(ToString(HeadingSource::kCourseOverGround), "course over ground");
  EXPECT_STREQ(ToString(GnssFixQuality::kRtkFixed), "RTK fixed");
  EXPECT_GT(FixQualityRank(GnssFixQuality::kRtkFixed), FixQualityRank(GnssFixQuality::kRtkFloat));
  EXPECT_GT(FixQualityRank(GnssFixQuality::kRtkFloat), FixQualityRank(GnssFixQuality::kDgps));
}

}  // namespace
}  // namespace rteb::hal
