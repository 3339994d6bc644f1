#include "rteb/hal/simulated_gnss_receiver.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/core/angle.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"
#include "rteb/hal/rtk_gps_localizer.hpp"
#include "rteb/hal/simulated_drive.hpp"

namespace rteb::hal {
namespace {

SimulatedGnssOptions NoiseFree() {
  SimulatedGnssOptions o;
  o.heading_noise_stddev_rad = 0.0;
  o.rtk_fixed_stddev_m = 0.0;
  o.rtk_float_stddev_m = 0.0;
  o.velocity_noise_stddev_mps = 0.0;
  return o;
}

std::vector<NmeaParseResult> ParseAll(const std::vector<std::string>& sentences) {
  std::vector<NmeaParseResult> out;
  for (const auto& s : sentences) out.push_back(ParseNmeaSentence(s));
  return out;
}

/// Feeds one epoch into the localiser through the byte-stream reader, as a serial port would.
void FeedEpoch(const std::vector<std::string>& sentences, double t, NmeaStreamReader* reader,
               RtkGpsLocalizer* localizer) {
  std::string bytes;
  for (const auto& s : sentences) bytes += s;
  for (const auto& r : reader->Feed(bytes)) ASSERT_TRUE(localizer->AddParseResult(r, t).ok());
}

TEST(SimulatedGnss, DefaultsAreValidAndBadOptionsThrow) {
  std::string why;
  EXPECT_TRUE(SimulatedGnssOptions().IsValid(&why)) << why;
  SimulatedGnssOptions bad;
  bad.dropout_probability = 1.5;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("dropout_probability"), std::string::npos);
  EXPECT_THROW(SimulatedGnssReceiver{bad}, std::invalid_argument);
  bad = SimulatedGnssOptions();
  bad.fix_schedule = {{5.0, GnssFixQuality::kRtkFloat}, {1.0, GnssFixQuality::kRtkFixed}};
  EXPECT_FALSE(bad.IsValid(&why));
  bad = SimulatedGnssOptions();
  bad.talker = "gp";
  EXPECT_FALSE(bad.IsValid(&why));
  bad = SimulatedGnssOptions();
  bad.date = NmeaDate{31, 4, 2024};  // 31 April
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("date"), std::string::npos);
}

TEST(SimulatedGnss, EmitsEveryConfiguredSentenceWithValidChecksums) {
  SimulatedGnssOptions o;
  o.talker = "GP";
  SimulatedGnssReceiver rx(o);
  rx.Sample(Pose2(0, 0, 0), 0.0);
  const auto results = ParseAll(rx.Sample(Pose2(0.2, 0, 0), 0.2));
  ASSERT_EQ(results.size(), 5u);
  for (const auto& r : results) {
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.sentence->talker, "GP");
  }
  EXPECT_TRUE(std::holds_alternative<GgaSentence>(results[0].sentence->message));
  EXPECT_TRUE(std::holds_alternative<RmcSentence>(results[1].sentence->message));
  EXPECT_TRUE(std::holds_alternative<VtgSentence>(results[2].sentence->message));
  EXPECT_TRUE(std::holds_alternative<GstSentence>(results[3].sentence->message));
  EXPECT_TRUE(std::holds_alternative<HdtSentence>(results[4].sentence->message));
  const auto& gga = std::get<GgaSentence>(results[0].sentence->message);
  EXPECT_EQ(gga.fix_quality, GnssFixQuality::kRtkFixed);
  EXPECT_NEAR(*gga.utc_time_s, 36000.2, 0.006);
  const auto& rmc = std::get<RmcSentence>(results[1].sentence->message);
  EXPECT_EQ(rmc.mode, 'R');
  EXPECT_NEAR(*rmc.speed_over_ground_mps, 1.0, 0.1);  // 0.2 m in 0.2 s, plus noise
  const auto& gst = std::get<GstSentence>(results[3].sentence->message);
  EXPECT_DOUBLE_EQ(*gst.latitude_stddev_m, 0.01);

  o.emit_vtg = false;
  o.dual_antenna = false;
  SimulatedGnssReceiver fewer(o);
  EXPECT_EQ(fewer.Sample(Pose2(), 0.0).size(), 3u);
}

TEST(SimulatedGnss, TheDateMovesOnAtMidnight) {
  auto date_and_time_at = [](const NmeaDate& start_date, double time_s) {
    SimulatedGnssOptions o;
    o.utc_time_of_day_at_zero_s = 86399.0;
    o.date = start_date;
    SimulatedGnssReceiver rx(o);
    const auto results = ParseAll(rx.Sample(Pose2(0, 0, 0), time_s));
    EXPECT_TRUE(results.size() > 1 && results[1].ok());
    const auto& rmc = std::get<RmcSentence>(results[1].sentence->message);
    return std::make_pair(*rmc.date, *rmc.utc_time_s);
  };
  auto [before, t_before] = date_and_time_at(NmeaDate{28, 2, 2024}, 0.5);
  EXPECT_EQ(before.day, 28);
  EXPECT_NEAR(t_before, 86399.5, 0.006);
  auto [leap_day, t_after] = date_and_time_at(NmeaDate{28, 2, 2024}, 2.0);
  EXPECT_EQ(leap_day.day, 29);  // 2024 is a leap year
  EXPECT_EQ(leap_day.month, 2);
  EXPECT_NEAR(t_after, 1.0, 0.006);
  auto [march, t_march] = date_and_time_at(NmeaDate{28, 2, 2023}, 2.0);
  EXPECT_EQ(march.day, 1);
  EXPECT_EQ(march.month, 3);
  auto [new_year, t_new_year] = date_and_time_at(NmeaDate{31, 12, 2024}, 86400.0 + 2.0);
  EXPECT_EQ(new_year.day, 2);
  EXPECT_EQ(new_year.month, 1);
  EXPECT_EQ(new_year.year, 2025);
  (void)t_march;
  (void)t_new_year;
}

TEST(SimulatedGnss, NoiseFreeReceiverAndLocaliserRecoverTheTruthWithALeverArm) {
  SimulatedGnssOptions o = NoiseFree();
  o.antenna_in_base_m = Eigen::Vector2d(0.4, 0.2);
  o.dual_antenna_heading_offset_rad = kPi / 2.0;
  SimulatedGnssReceiver rx(o);
  RtkGpsLocalizer::Options lo;
  lo.antenna_in_base_m = o.antenna_in_base_m;
  lo.dual_antenna_heading_offset_rad = o.dual_antenna_heading_offset_rad;
  RtkGpsLocalizer loc(o.datum, lo);
  NmeaStreamReader reader;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.1 * i;
    const Pose2 truth(100.0 + 3.0 * std::cos(0.2 * t), -50.0 + 3.0 * std::sin(0.2 * t), 0.2 * t + kPi / 2.0);
    FeedEpoch(rx.Sample(truth, t), t, &reader, &loc);
    const LocalizedPose p = loc.GetPose(t);
    ASSERT_TRUE(p.ok()) << p.message;
    // Encoding precision: 1e-7 arc-minutes (0.2 mm) and 0.001 deg of heading (0.4 mm of lever arm).
    EXPECT_NEAR(p.pose_in_map.x(), truth.x(), 1e-3);
    EXPECT_NEAR(p.pose_in_map.y(), truth.y(), 1e-3);
    EXPECT_NEAR(AngleDiff(p.pose_in_map.theta(), truth.theta()), 0.0, 2e-5);
    EXPECT_TRUE(p.covariance_from_gst);
  }
  EXPECT_EQ(reader.statistics().sentences_failed, 0u);
}

TEST(SimulatedGnss, NoiseHasTheSigmaOfTheFixQuality) {
  SimulatedGnssOptions o;
  o.fix_schedule = {{100.0, GnssFixQuality::kRtkFloat}};
  SimulatedGnssReceiver rx(o);
  RtkGpsLocalizer::Options lo;
  lo.min_fix_quality = GnssFixQuality::kRtkFloat;
  RtkGpsLocalizer loc(o.datum, lo);
  const Pose2 truth(5.0, 5.0, 0.0);
  for (const auto& [start, sigma] : {std::pair{0.0, 0.01}, std::pair{100.0, 0.2}}) {
    double sum2 = 0.0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      const double t = start + 0.1 * i;
      for (const auto& r : ParseAll(rx.Sample(truth, t))) ASSERT_TRUE(loc.AddParseResult(r, t).ok());
      const LocalizedPose p = loc.GetPose(t);
      ASSERT_TRUE(p.ok()) << p.message;
      sum2 += (p.pose_in_map.position() - truth.position()).squaredNorm();
      EXPECT_NEAR(p.covariance(0, 0), sigma * sigma, 1e-9);
    }
    const double per_axis = std::sqrt(sum2 / (2 * n));
    EXPECT_NEAR(per_axis, sigma, 0.15 * sigma) << "sigma " << sigma;
  }
}

TEST(SimulatedGnss, FixQualityScheduleDrivesTheLocaliserGate) {
  SimulatedGnssOptions o = NoiseFree();
  o.fix_schedule = {{1.0, GnssFixQuality::kRtkFloat}, {2.0, GnssFixQuality::kInvalid}, {3.0, GnssFixQuality::kRtkFixed}};
  SimulatedGnssReceiver rx(o);
  RtkGpsLocalizer loc(o.datum);
  NmeaStreamReader reader;
  for (int i = 0; i < 40; ++i) {
    const double t = 0.1 * i + 0.05;
    FeedEpoch(rx.Sample(Pose2(1, 1, 0.3), t), t, &reader, &loc);
    const LocalizedPose p = loc.GetPose(t);
    const GnssFixQuality expected = rx.FixQualityAt(t);
    EXPECT_EQ(p.fix_quality, expected) << t;
    if (expected == GnssFixQuality::kRtkFixed) {
      EXPECT_TRUE(p.ok()) << t << " " << p.message;
    } else {
      EXPECT_EQ(p.status, PoseStatus::kFixQualityTooLow) << t;
    }
  }
  EXPECT_EQ(reader.statistics().sentences_failed, 0u);
}

TEST(SimulatedGnss, OutagesAndDropoutsSilenceTheReceiverAndTheLocaliserGoesStale) {
  SimulatedGnssOptions o = NoiseFree();
  o.outages = {{1.0, 2.0}};
  SimulatedGnssReceiver rx(o);
  RtkGpsLocalizer::Options lo;
  lo.staleness_timeout_s = 0.35;
  RtkGpsLocalizer loc(o.datum, lo);
  NmeaStreamReader reader;
  for (int i = 0; i < 30; ++i) {
    const double t = 0.1 * i + 0.05;  // samples off the window edges
    const auto sentences = rx.Sample(Pose2(), t);
    EXPECT_EQ(sentences.empty(), t > 1.0 && t < 2.0) << t;
    EXPECT_EQ(rx.InOutage(t), t > 1.0 && t < 2.0) << t;
    FeedEpoch(sentences, t, &reader, &loc);
    // The last position before the outage is at 0.95 s: stale once older than 0.35 s.
    EXPECT_EQ(loc.GetPose(t).status, t > 1.3 && t < 2.0 ? PoseStatus::kStale : PoseStatus::kOk) << t;
  }
  o.outages.clear();
  o.dropout_probability = 0.5;
  SimulatedGnssReceiver lossy(o);
  int silent = 0;
  for (int i = 0; i < 400; ++i) silent += lossy.Sample(Pose2(), 0.1 * i).empty() ? 1 : 0;
  EXPECT_GT(silent, 140);
  EXPECT_LT(silent, 260);
}

TEST(SimulatedGnss, CorruptedBytesAreCaughtByTheChecksum) {
  SimulatedGnssOptions o;
  o.byte_corruption_probability = 0.003;
  SimulatedGnssReceiver rx(o);
  NmeaStreamReader reader;
  for (int i = 0; i < 400; ++i) {
    std::string bytes;
    for (const auto& s : rx.Sample(Pose2(0.1 * i, 0, 0), 0.1 * i)) bytes += s;
    reader.Feed(bytes);
  }
  EXPECT_GT(reader.statistics().sentences_failed, 50u);
  EXPECT_GT(reader.statistics().sentences_ok, 1000u);
}

TEST(SimulatedGnss, CourseOverGroundHeadingWithoutADualAntenna) {
  SimulatedGnssOptions o;
  o.dual_antenna = false;
  SimulatedGnssReceiver rx(o);
  RtkGpsLocalizer loc(o.datum);
  const double yaw = 2.0;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.2 * i;
    const Pose2 truth(Eigen::Vector2d(std::cos(yaw), std::sin(yaw)) * 1.0 * t, yaw);  // 1 m/s
    for (const auto& r : ParseAll(rx.Sample(truth, t))) ASSERT_TRUE(loc.AddParseResult(r, t).ok());
    const LocalizedPose p = loc.GetPose(t);
    if (i == 0) {
      EXPECT_EQ(p.status, PoseStatus::kNoHeading);  // no velocity yet
      continue;
    }
    ASSERT_TRUE(p.ok()) << p.message;
    EXPECT_EQ(p.heading_source, HeadingSource::kCourseOverGround);
    EXPECT_NEAR(AngleDiff(p.pose_in_map.theta(), yaw), 0.0, 0.05);
  }
}

TEST(SimulatedGnss, ClosedLoopWithTheSimulatedDrive) {
  SimulatedDriveOptions drive_options;
  drive_options.speed_process_noise_mps = 0.02;
  SimulatedAckermannDrive drive(drive_options);
  SimulatedGnssOptions gnss_options;
  gnss_options.antenna_in_base_m = Eigen::Vector2d(0.3, 0.0);
  SimulatedGnssReceiver rx(gnss_options);
  RtkGpsLocalizer::Options lo;
  lo.antenna_in_base_m = gnss_options.antenna_in_base_m;
  RtkGpsLocalizer loc(gnss_options.datum, lo);
  NmeaStreamReader reader;
  drive.SendCommand({1.0, 0.25});
  double worst_position = 0.0, worst_heading = 0.0;
  for (int i = 1; i <= 200; ++i) {  // 20 s at 10 Hz
    ASSERT_TRUE(drive.Step(0.1).ok());
    const double t = drive.time_s();
    FeedEpoch(rx.Sample(drive.pose(), t), t, &reader, &loc);
    const LocalizedPose p = loc.GetPose(t);
    ASSERT_TRUE(p.ok()) << p.message;
    worst_position = std::max(worst_position, Distance(p.pose_in_map, drive.pose()));
    worst_heading = std::max(worst_heading, std::abs(AngleDiff(p.pose_in_map.theta(), drive.pose().theta())));
  }
  EXPECT_LT(worst_position, 0.06);  // ~5 sigma of 1 cm per axis
  EXPECT_LT(worst_heading, 0.012);  // ~5 sigma of 2 mrad
  EXPECT_GT(drive.odometer_m(), 15.0);
}

}  // namespace
}  // namespace rteb::hal
