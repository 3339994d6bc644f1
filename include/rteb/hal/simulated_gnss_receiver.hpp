#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rteb/core/pose2.hpp"
#include "rteb/hal/export.hpp"
#include "rteb/hal/geodesy.hpp"
#include "rteb/hal/nmea.hpp"

namespace rteb::hal {

/// Settings of `SimulatedGnssReceiver`.
struct SimulatedGnssOptions {
  /// From this time on (seconds, the `Sample` clock) the receiver reports `quality`.
  struct FixChange {
    double start_time_s = 0.0;
    GnssFixQuality quality = GnssFixQuality::kRtkFixed;
  };
  /// The receiver is silent (emits nothing) in [start_time_s, end_time_s).
  struct Outage {
    double start_time_s = 0.0;
    double end_time_s = 0.0;
  };

  /// The map frame's datum: the truth poses are ENU about it.
  GeodeticPoint datum{51.0, 0.0, 50.0};
  /// Primary antenna in the vehicle frame (x forward, y left) relative to the rear axle, metres.
  Eigen::Vector2d antenna_in_base_m = Eigen::Vector2d::Zero();
  /// Antenna height above the datum's ENU plane, metres.
  double antenna_up_m = 1.0;
  /// Emit HDT (a dual-antenna receiver). Heading only with an RTK (fixed or float) fix.
  bool dual_antenna = true;
  /// Direction of the antenna baseline in the vehicle frame, radians (see
  /// `RtkGpsLocalizer::Options::dual_antenna_heading_offset_rad`).
  double dual_antenna_heading_offset_rad = 0.0;
  /// 1-sigma HDT noise, radians (>= 0).
  double heading_noise_stddev_rad = 0.002;
  /// 1-sigma horizontal position noise per fix quality, metres (>= 0); GST reports them.
  double rtk_fixed_stddev_m = 0.01;
  double rtk_float_stddev_m = 0.2;
  double dgps_stddev_m = 0.5;
  double gps_stddev_m = 2.0;
  /// 1-sigma noise on the velocity behind speed and course over ground, m/s (>= 0).
  double velocity_noise_stddev_mps = 0.01;
  /// Quality at time 0, then `fix_schedule` (sorted by start time) changes it.
  GnssFixQuality initial_fix_quality = GnssFixQuality::kRtkFixed;
  std::vector<FixChange> fix_schedule;
  /// Scheduled silences.
  std::vector<Outage> outages;
  /// Probability that one `Sample` emits nothing (random dropout), [0, 1].
  double dropout_probability = 0.0;
  /// Probability that a byte of the output is corrupted (one bit flipped), [0, 1]; the checksum
  /// should then reject the sentence.
  double byte_corruption_probability = 0.0;
  /// Which sentences to emit.
  bool emit_gga = true;
  bool emit_rmc = true;
  bool emit_vtg = true;
  bool emit_gst = true;
  /// Talker id, two upper-case letters.
  std::string talker = "GN";
  /// Reported in GGA.
  int satellites_used = 16;
  double hdop = 0.7;
  /// Geoid separation reported in GGA, metres: altitude_msl = ellipsoidal height - this.
  double geoid_separation_m = 47.0;
  /// Age of corrections reported with DGPS/RTK fixes, seconds (>= 0).
  double age_of_corrections_s = 1.0;
  /// UTC seconds of day at `Sample` time 0 ([0, 86400)), and the date in RMC on that day (a run
  /// that passes midnight reports the days after it).
  double utc_time_of_day_at_zero_s = 36000.0;
  NmeaDate date{1, 6, 2024};
  /// Seed of the noise generator.
  std::uint64_t seed = 1;

  /// True when every field is inside its bound; otherwise `why` names the field.
  RTEB_HAL_EXPORT bool IsValid(std::string* why) const;
};

/// A simulated RTK-GPS receiver: observes the simulated truth and answers in NMEA 0183, so that
/// the real parser and localiser run in the loop. Each `Sample` is one epoch: GGA, RMC, VTG, GST
/// and (dual antenna) HDT, with Gaussian noise whose sigma follows the current fix quality and is
/// reported in GST. Fix quality follows `fix_schedule`; outages and random dropouts emit
/// nothing; quality kInvalid emits sentences without a position (status V), like a real
/// receiver that lost its fix. Speed and course over ground come from the antenna's
/// displacement since the previous `Sample`.
///
/// Deterministic (seeded); not thread-safe (one simulation thread).
class RTEB_HAL_EXPORT SimulatedGnssReceiver {
 public:
  /// Default options.
  SimulatedGnssReceiver();
  /// Throws std::invalid_argument when `options` are invalid.
  explicit SimulatedGnssReceiver(const SimulatedGnssOptions& options);

  /// One epoch at `time_s` (seconds, non-decreasing between calls) for the vehicle's true pose
  /// (rear-axle centre, map frame): the sentences, each "$...*hh\r\n". Empty during an outage
  /// or dropout, or when `time_s` is not finite or earlier than the previous call.
  std::vector<std::string> Sample(const rteb::Pose2& truth_in_map, double time_s);

  /// The fix quality the schedule gives at `time_s`.
  GnssFixQuality FixQualityAt(double time_s) const;
  /// True when `time_s` is inside a scheduled outage.
  bool InOutage(double time_s) const;

  const LocalEnuFrame& map_frame() const { return frame_; }
  const SimulatedGnssOptions& options() const { return options_; }

 private:
  double StddevFor(GnssFixQuality quality) const;
  double Gaussian(double stddev);
  void Corrupt(std::string* sentence);

  SimulatedGnssOptions options_;
  LocalEnuFrame frame_;
  std::mt19937_64 rng_;
  std::optional<Eigen::Vector2d> previous_antenna_;
  double previous_time_s_ = 0.0;
  bool has_previous_time_ = false;
};

}  // namespace rteb::hal
