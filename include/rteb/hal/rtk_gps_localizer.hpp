#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/core/result.hpp"
#include "rteb/hal/export.hpp"
#include "rteb/hal/geodesy.hpp"
#include "rteb/hal/nmea.hpp"

namespace rteb::hal {

/// Why `RtkGpsLocalizer::GetPose` has or has no pose.
enum class PoseStatus {
  /// A pose is available.
  kOk,
  /// No GGA with a position has been received yet (or since `Reset`).
  kNoFix,
  /// The latest GGA's fix quality is below `Options::min_fix_quality`.
  kFixQualityTooLow,
  /// The latest usable position is older than `Options::staleness_timeout_s`.
  kStale,
  /// Position fine, but neither a fresh dual-antenna heading nor a usable course over ground.
  kNoHeading,
  /// The query time is not finite or lies before the data already received.
  kInvalidTime,
};

/// The enumerator name without the leading k, e.g. "FixQualityTooLow".
RTEB_HAL_EXPORT const char* ToString(PoseStatus status);

/// Where the heading of a pose came from.
enum class HeadingSource {
  kNone,
  /// HDT from a dual-antenna receiver.
  kDualAntenna,
  /// Course over ground (RMC or VTG) while moving faster than the threshold.
  kCourseOverGround,
};

/// "none", "dual antenna", "course over ground".
RTEB_HAL_EXPORT const char* ToString(HeadingSource source);

/// The answer of `RtkGpsLocalizer::GetPose`: a pose with covariance, or why there is none.
struct LocalizedPose {
  PoseStatus status = PoseStatus::kNoFix;
  /// Empty when ok; otherwise the reason, with the numbers (quality seen, age, speed).
  std::string message = "no position received yet";
  /// The rear-axle centre and vehicle heading in the map frame (ENU about the datum: x east,
  /// y north, theta counter-clockwise from east). Meaningful only when ok().
  rteb::Pose2 pose_in_map;
  /// Covariance of (x m, y m, theta rad), including the lever-arm coupling.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  /// True when the position covariance came from a fresh GST, false when from
  /// `Options::fallback_position_stddev_m`.
  bool covariance_from_gst = false;
  HeadingSource heading_source = HeadingSource::kNone;
  /// Fix quality of the latest GGA (kInvalid when none).
  GnssFixQuality fix_quality = GnssFixQuality::kInvalid;
  /// Receive time of the GGA the position comes from, seconds (caller's clock).
  double position_time_s = 0.0;
  /// Query time minus position_time_s, seconds.
  double age_s = 0.0;

  bool ok() const { return status == PoseStatus::kOk; }
};

/// Turns an RTK-GPS receiver's NMEA sentences into a vehicle pose in the local map frame
/// (docs/DESIGN.md section 9; the paper localises its Hunter 2.0 with a Trimble RTK-GPS, section VI).
///
/// - Position: GGA latitude/longitude/height -> ECEF -> ENU about the datum; the antenna's lever
///   arm is removed with the heading, so the pose is that of the rear-axle centre.
/// - Heading: HDT (dual antenna, corrected by the baseline's mounting angle) while fresh;
///   otherwise course over ground from RMC/VTG while the speed is at least
///   `min_course_speed_mps` (plus pi when `SetDrivingDirection(kReverse)`). Course over ground
///   is the antenna's direction of travel: with a lever arm ahead of the axle it differs from the
///   heading by atan(lever_x * curvature) while turning; prefer a dual antenna when that matters.
/// - Covariance: GST's error ellipse (or its latitude/longitude sigmas) while fresh, else the
///   fallback sigma; heading variance from the source; the lever arm couples them.
/// - Gating: the latest GGA must meet `min_fix_quality`; the position must be younger than
///   `staleness_timeout_s`. Every refusal says why (`LocalizedPose::status`, `message`).
///
/// Time is never read from a clock: every call takes the caller's time in seconds (any
/// monotonic clock, the same for all calls), so results are deterministic.
/// Not thread-safe: feed and query from one thread, or guard it with a mutex.
class RTEB_HAL_EXPORT RtkGpsLocalizer {
 public:
  struct Options {
    /// Worst acceptable fix quality (ranked by `FixQualityRank`). RTK fixed by default: the
    /// paper's navigation relies on centimetre positions.
    GnssFixQuality min_fix_quality = GnssFixQuality::kRtkFixed;
    /// A position (and a GST) older than this is stale, seconds (> 0). 0.5 s tolerates two lost
    /// epochs of a 5 Hz receiver.
    double staleness_timeout_s = 0.5;
    /// A heading (HDT, or the last course over ground above the speed threshold) older than
    /// this is not used, seconds (> 0).
    double heading_timeout_s = 1.0;
    /// Primary antenna position in the vehicle frame (x forward, y left), relative to the
    /// rear-axle centre, metres.
    Eigen::Vector2d antenna_in_base_m = Eigen::Vector2d::Zero();
    /// Direction of the dual-antenna baseline (the direction HDT reports) in the vehicle frame,
    /// radians counter-clockwise from the vehicle's x axis; 0 when the baseline points forward,
    /// pi/2 when it points to the left.
    double dual_antenna_heading_offset_rad = 0.0;
    /// Use HDT when present.
    bool use_dual_antenna_heading = true;
    /// Use course over ground (RMC, VTG) when no fresh HDT.
    bool use_course_over_ground = true;
    /// Course over ground is used only at or above this speed, m/s (> 0).
    double min_course_speed_mps = 0.3;
    /// 1-sigma heading error of HDT, radians (> 0).
    double dual_antenna_heading_stddev_rad = 0.005;
    /// 1-sigma velocity error behind course over ground, m/s (> 0): sigma_theta = this / speed.
    double course_velocity_stddev_mps = 0.05;
    /// 1-sigma horizontal position error used when no fresh GST is available, metres (> 0).
    double fallback_position_stddev_m = 0.05;

    /// True when every field is finite and inside its bound; otherwise `why` names the field.
    RTEB_HAL_EXPORT bool IsValid(std::string* why) const;
  };

  /// The map frame is ENU about `datum`; default options. Throws std::invalid_argument when
  /// `datum` is invalid.
  explicit RtkGpsLocalizer(const GeodeticPoint& datum);
  /// The map frame is ENU about `datum`. Throws std::invalid_argument when `datum` or `options`
  /// are invalid.
  RtkGpsLocalizer(const GeodeticPoint& datum, const Options& options);

  /// Feeds one parsed sentence received at `receive_time_s`. Error when the time is not finite
  /// or earlier than a previous one, or when a GGA has no position despite a fix. Sentences of
  /// other kinds than GGA, RMC, VTG, GST and HDT are not possible (the variant); invalid RMC/VTG
  /// (status V / mode N) and empty HDT are accepted and simply carry no heading.
  rteb::Status AddSentence(const NmeaSentence& sentence, double receive_time_s);
  /// Convenience for the stream reader's output: error results are ignored (Status::Ok, nothing
  /// changes), successes go to `AddSentence`.
  rteb::Status AddParseResult(const NmeaParseResult& result, double receive_time_s);

  /// Tells which way the vehicle drives, for course-over-ground heading (forward by default).
  void SetDrivingDirection(rteb::Direction direction) { direction_ = direction; }

  /// The pose at `now_s` (the latest measurement, not extrapolated), or why there is none.
  LocalizedPose GetPose(double now_s) const;

  const LocalEnuFrame& map_frame() const { return frame_; }
  const Options& options() const { return options_; }

  /// Forgets every sentence received (keeps the datum, the options and the driving direction
  /// last set, which is not a sentence's).
  void Reset();

 private:
  struct TimedPosition {
    Eigen::Vector3d enu_m;
    GnssFixQuality quality;
    double time_s;
  };
  struct TimedHeading {
    double yaw_rad;  // of the vehicle, ENU, after mounting offset / reversing
    double stddev_rad;
    double time_s;
  };

  void AddCourse(double course_deg, double speed_mps, double time_s);

  LocalEnuFrame frame_;
  Options options_;
  rteb::Direction direction_ = rteb::Direction::kForward;
  double last_time_s_ = -1e300;
  std::optional<GnssFixQuality> last_quality_;
  // Whether the latest GGA carried a position (a GGA without one, fix quality 0, means the
  // receiver has lost it, even when it arrives with the same receive time as the last good one).
  bool latest_gga_has_position_ = false;
  std::optional<TimedPosition> position_;  // latest GGA with a position
  std::optional<TimedHeading> hdt_heading_;
  std::optional<TimedHeading> course_heading_;
  std::optional<double> last_speed_mps_;
  std::optional<Eigen::Matrix2d> gst_covariance_;
  double gst_time_s_ = 0.0;
};

}  // namespace rteb::hal
