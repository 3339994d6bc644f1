#include "rteb/hal/rtk_gps_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "rteb/core/angle.hpp"

namespace rteb::hal {

namespace {

constexpr double kDegToRad = rteb::kPi / 180.0;

/// Compass degrees (clockwise from north) -> ENU yaw (counter-clockwise from east), radians.
double CompassToYaw(double compass_deg) { return rteb::WrapAngle(rteb::kPi / 2.0 - compass_deg * kDegToRad); }

std::string Format(double value) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(3);
  s << value;
  return s.str();
}

bool FiniteNonNegative(const std::optional<double>& v) { return !v || (std::isfinite(*v) && *v >= 0.0); }

}  // namespace

const char* ToString(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk:
      return "Ok";
    case PoseStatus::kNoFix:
      return "NoFix";
    case PoseStatus::kFixQualityTooLow:
      return "FixQualityTooLow";
    case PoseStatus::kStale:
      return "Stale";
    case PoseStatus::kNoHeading:
      return "NoHeading";
    case PoseStatus::kInvalidTime:
      return "InvalidTime";
  }
  return "Unknown";
}

const char* ToString(HeadingSource source) {
  switch (source) {
    case HeadingSource::kNone:
      return "none";
    case HeadingSource::kDualAntenna:
      return "dual antenna";
    case HeadingSource::kCourseOverGround:
      return "course over ground";
  }
  return "unknown";
}

bool RtkGpsLocalizer::Options::IsValid(std::string* why) const {
  auto fail = [why](const char* msg) {
    if (why) *why = std::string("RtkGpsLocalizer::Options: ") + msg;
    return false;
  };
  const int q = static_cast<int>(min_fix_quality);
  if (q > 8) return fail("min_fix_quality must be a GGA quality 0..8");
  if (!(std::isfinite(staleness_timeout_s) && staleness_timeout_s > 0.0)) {
    return fail("staleness_timeout_s must be finite and > 0");
  }
  if (!(std::isfinite(heading_timeout_s) && heading_timeout_s > 0.0)) {
    return fail("heading_timeout_s must be finite and > 0");
  }
  if (!antenna_in_base_m.allFinite()) return fail("antenna_in_base_m must be finite");
  if (!std::isfinite(dual_antenna_heading_offset_rad)) return fail("dual_antenna_heading_offset_rad must be finite");
  if (!(std::isfinite(min_course_speed_mps) && min_course_speed_mps > 0.0)) {
    return fail("min_course_speed_mps must be finite and > 0");
  }
  if (!(std::isfinite(dual_antenna_heading_stddev_rad) && dual_antenna_heading_stddev_rad > 0.0)) {
    return fail("dual_antenna_heading_stddev_rad must be finite and > 0");
  }
  if (!(std::isfinite(course_velocity_stddev_mps) && course_velocity_stddev_mps > 0.0)) {
    return fail("course_velocity_stddev_mps must be finite and > 0");
  }
  if (!(std::isfinite(fallback_position_stddev_m) && fallback_position_stddev_m > 0.0)) {
    return fail("fallback_position_stddev_m must be finite and > 0");
  }
  if (!use_dual_antenna_heading && !use_course_over_ground) {
    return fail("use_dual_antenna_heading and use_course_over_ground are both false: no heading source");
  }
  return true;
}

namespace {
const RtkGpsLocalizer::Options& CheckedOptions(const RtkGpsLocalizer::Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  return options;
}
}  // namespace

RtkGpsLocalizer::RtkGpsLocalizer(const GeodeticPoint& datum) : RtkGpsLocalizer(datum, Options()) {}

RtkGpsLocalizer::RtkGpsLocalizer(const GeodeticPoint& datum, const Options& options)
    : frame_(datum), options_(CheckedOptions(options)) {}

void RtkGpsLocalizer::Reset() {
  last_time_s_ = -1e300;
  last_quality_.reset();
  latest_gga_has_position_ = false;
  position_.reset();
  hdt_heading_.reset();
  course_heading_.reset();
  last_speed_mps_.reset();
  gst_covariance_.reset();
  gst_time_s_ = 0.0;
}

rteb::Status RtkGpsLocalizer::AddParseResult(const NmeaParseResult& result, double receive_time_s) {
  if (!result.ok() || !result.sentence) return rteb::Status::Ok();
  return AddSentence(*result.sentence, receive_time_s);
}

void RtkGpsLocalizer::AddCourse(double course_deg, double speed_mps, double time_s) {
  last_speed_mps_ = speed_mps;
  if (speed_mps < options_.min_course_speed_mps) return;
  double yaw = CompassToYaw(course_deg);
  if (direction_ == rteb::Direction::kReverse) yaw = rteb::WrapAngle(yaw + rteb::kPi);
  const double stddev = std::min(rteb::kPi, options_.course_velocity_stddev_mps / speed_mps);
  course_heading_ = TimedHeading{yaw, stddev, time_s};
}

rteb::Status RtkGpsLocalizer::AddSentence(const NmeaSentence& sentence, double receive_time_s) {
  if (!std::isfinite(receive_time_s)) return rteb::Status::Error("RtkGpsLocalizer: receive time is not finite");
  if (receive_time_s < last_time_s_) {
    return rteb::Status::Error("RtkGpsLocalizer: receive time " + Format(receive_time_s) +
                               " s is earlier than the previous " + Format(last_time_s_) + " s");
  }

  if (const auto* gga = std::get_if<GgaSentence>(&sentence.message)) {
    const int q = static_cast<int>(gga->fix_quality);
    if (q > 8) return rteb::Status::Error("RtkGpsLocalizer: GGA fix quality out of range");
    const bool has_position = gga->latitude_deg && gga->longitude_deg;
    if (!has_position && gga->fix_quality != GnssFixQuality::kInvalid) {
      return rteb::Status::Error(std::string("RtkGpsLocalizer: GGA without a position but with fix quality ") +
                                 ToString(gga->fix_quality));
    }
    if (has_position) {
      GeodeticPoint point;
      point.latitude_deg = *gga->latitude_deg;
      point.longitude_deg = *gga->longitude_deg;
      // Ellipsoidal height = altitude above the geoid + geoid separation. Without an altitude
      // the datum's height is assumed (it barely moves east/north).
      point.height_m = gga->altitude_msl_m ? *gga->altitude_msl_m + gga->geoid_separation_m.value_or(0.0)
                                           : frame_.datum().height_m;
      std::string why;
      if (!point.IsValid(&why)) return rteb::Status::Error("RtkGpsLocalizer: GGA position: " + why);
      position_ = TimedPosition{frame_.GeodeticToEnu(point), gga->fix_quality, receive_time_s};
    }
    last_quality_ = gga->fix_quality;
    latest_gga_has_position_ = has_position;
  } else if (const auto* rmc = std::get_if<RmcSentence>(&sentence.message)) {
    if (!FiniteNonNegative(rmc->speed_over_ground_mps) ||
        (rmc->course_over_ground_deg && !std::isfinite(*rmc->course_over_ground_deg))) {
      return rteb::Status::Error("RtkGpsLocalizer: RMC speed or course is not finite");
    }
    if (rmc->IsValid() && rmc->speed_over_ground_mps) {
      if (rmc->course_over_ground_deg) {
        AddCourse(*rmc->course_over_ground_deg, *rmc->speed_over_ground_mps, receive_time_s);
      } else {
        last_speed_mps_ = *rmc->speed_over_ground_mps;
      }
    }
  } else if (const auto* vtg = std::get_if<VtgSentence>(&sentence.message)) {
    if (!FiniteNonNegative(vtg->speed_over_ground_mps) ||
        (vtg->course_true_deg && !std::isfinite(*vtg->course_true_deg))) {
      return rteb::Status::Error("RtkGpsLocalizer: VTG speed or course is not finite");
    }
    if (vtg->IsValid() && vtg->speed_over_ground_mps) {
      if (vtg->course_true_deg) {
        AddCourse(*vtg->course_true_deg, *vtg->speed_over_ground_mps, receive_time_s);
      } else {
        last_speed_mps_ = *vtg->speed_over_ground_mps;
      }
    }
  } else if (const auto* gst = std::get_if<GstSentence>(&sentence.message)) {
    if (!FiniteNonNegative(gst->semi_major_stddev_m) || !FiniteNonNegative(gst->semi_minor_stddev_m) ||
        !FiniteNonNegative(gst->latitude_stddev_m) || !FiniteNonNegative(gst->longitude_stddev_m) ||
        (gst->semi_major_orientation_deg && !std::isfinite(*gst->semi_major_orientation_deg))) {
      return rteb::Status::Error("RtkGpsLocalizer: GST sigmas must be finite and >= 0");
    }
    if (gst->semi_major_stddev_m && gst->semi_minor_stddev_m && gst->semi_major_orientation_deg) {
      // The ellipse's major axis points at `orientation` clockwise from north: in (east, north)
      // its unit vector is (sin, cos).
      const double o = *gst->semi_major_orientation_deg * kDegToRad;
      const Eigen::Vector2d major(std::sin(o), std::cos(o));
      const Eigen::Vector2d minor(std::cos(o), -std::sin(o));
      const double a = *gst->semi_major_stddev_m, b = *gst->semi_minor_stddev_m;
      gst_covariance_ = Eigen::Matrix2d(a * a * major * major.transpose() + b * b * minor * minor.transpose());
      gst_time_s_ = receive_time_s;
    } else if (gst->latitude_stddev_m && gst->longitude_stddev_m) {
      Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
      c(0, 0) = *gst->longitude_stddev_m * *gst->longitude_stddev_m;
      c(1, 1) = *gst->latitude_stddev_m * *gst->latitude_stddev_m;
      gst_covariance_ = c;
      gst_time_s_ = receive_time_s;
    }
  } else if (const auto* hdt = std::get_if<HdtSentence>(&sentence.message)) {
    if (hdt->heading_true_deg) {
      if (!std::isfinite(*hdt->heading_true_deg)) return rteb::Status::Error("RtkGpsLocalizer: HDT heading is not finite");
      const double yaw = rteb::WrapAngle(CompassToYaw(*hdt->heading_true_deg) - options_.dual_antenna_heading_offset_rad);
      hdt_heading_ = TimedHeading{yaw, options_.dual_antenna_heading_stddev_rad, receive_time_s};
    }
  }
  last_time_s_ = receive_time_s;
  return rteb::Status::Ok();
}

LocalizedPose RtkGpsLocalizer::GetPose(double now_s) const {
  LocalizedPose out;
  auto refuse = [&out](PoseStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    return out;
  };
  if (!std::isfinite(now_s)) return refuse(PoseStatus::kInvalidTime, "query time is not finite");
  if (now_s < last_time_s_) {
    return refuse(PoseStatus::kInvalidTime, "query time " + Format(now_s) + " s is before the last sentence at " +
                                                Format(last_time_s_) + " s");
  }
  if (!last_quality_) return refuse(PoseStatus::kNoFix, "no GGA received yet");
  out.fix_quality = *last_quality_;
  if (!MeetsFixQuality(*last_quality_, options_.min_fix_quality)) {
    return refuse(PoseStatus::kFixQualityTooLow, std::string("fix quality ") + ToString(*last_quality_) + " (" +
                                                     std::to_string(static_cast<int>(*last_quality_)) +
                                                     ") is below the required " + ToString(options_.min_fix_quality));
  }
  if (!position_ || !latest_gga_has_position_) {
    return refuse(PoseStatus::kNoFix, "the latest GGA has no position");
  }
  out.position_time_s = position_->time_s;
  out.age_s = now_s - position_->time_s;
  if (out.age_s > options_.staleness_timeout_s) {
    return refuse(PoseStatus::kStale, "the last position is " + Format(out.age_s) + " s old (timeout " +
                                          Format(options_.staleness_timeout_s) + " s)");
  }

  const TimedHeading* heading = nullptr;
  if (options_.use_dual_antenna_heading && hdt_heading_ && now_s - hdt_heading_->time_s <= options_.heading_timeout_s) {
    heading = &*hdt_heading_;
    out.heading_source = HeadingSource::kDualAntenna;
  } else if (options_.use_course_over_ground && course_heading_ &&
             now_s - course_heading_->time_s <= options_.heading_timeout_s) {
    heading = &*course_heading_;
    out.heading_source = HeadingSource::kCourseOverGround;
  }
  if (heading == nullptr) {
    std::string why = "no heading:";
    if (options_.use_dual_antenna_heading) {
      why += " no dual-antenna HDT within " + Format(options_.heading_timeout_s) + " s;";
    }
    if (options_.use_course_over_ground) {
      why += " course over ground needs speed >= " + Format(options_.min_course_speed_mps) + " m/s (last " +
             (last_speed_mps_ ? Format(*last_speed_mps_) + " m/s" : std::string("none")) + ") within " +
             Format(options_.heading_timeout_s) + " s";
    }
    return refuse(PoseStatus::kNoHeading, why);
  }

  const double theta = heading->yaw_rad;
  const double c = std::cos(theta), s = std::sin(theta);
  const Eigen::Vector2d& arm = options_.antenna_in_base_m;
  const Eigen::Vector2d arm_in_map(c * arm.x() - s * arm.y(), s * arm.x() + c * arm.y());
  const Eigen::Vector2d axle = position_->enu_m.head<2>() - arm_in_map;
  out.pose_in_map = rteb::Pose2(axle, theta);

  Eigen::Matrix2d position_cov;
  if (gst_covariance_ && now_s - gst_time_s_ <= options_.staleness_timeout_s) {
    position_cov = *gst_covariance_;
    out.covariance_from_gst = true;
  } else {
    const double sigma = options_.fallback_position_stddev_m;
    position_cov = Eigen::Matrix2d::Identity() * sigma * sigma;
  }
  // axle = antenna - R(theta) arm: d(axle)/d(theta) = -R'(theta) arm = -(-arm_in_map.y, arm_in_map.x).
  const Eigen::Vector2d j(arm_in_map.y(), -arm_in_map.x());
  const double var_theta = heading->stddev_rad * heading->stddev_rad;
  out.covariance.topLeftCorner<2, 2>() = position_cov + j * j.transpose() * var_theta;
  out.covariance.topRightCorner<2, 1>() = j * var_theta;
  out.covariance.bottomLeftCorner<1, 2>() = (j * var_theta).transpose();
  out.covariance(2, 2) = var_theta;
  out.status = PoseStatus::kOk;
  out.message.clear();
  return out;
}

}  // namespace rteb::hal
