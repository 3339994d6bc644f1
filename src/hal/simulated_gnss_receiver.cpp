#include "rteb/hal/simulated_gnss_receiver.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "rteb/core/angle.hpp"

namespace rteb::hal {

namespace {
constexpr double kRadToDeg = 180.0 / rteb::kPi;

/// ENU yaw (counter-clockwise from east, radians) -> compass degrees in [0, 360).
double YawToCompassDeg(double yaw_rad) {
  double deg = 90.0 - yaw_rad * kRadToDeg;
  deg = std::fmod(deg, 360.0);
  if (deg < 0.0) deg += 360.0;
  if (deg >= 360.0) deg -= 360.0;
  return deg;
}

bool IsRtk(GnssFixQuality q) { return q == GnssFixQuality::kRtkFixed || q == GnssFixQuality::kRtkFloat; }

bool QualityInRange(GnssFixQuality q) { return static_cast<int>(q) <= 8; }

/// The FAA mode letter RMC/VTG report for a GGA quality.
char ModeFor(GnssFixQuality q) {
  switch (q) {
    case GnssFixQuality::kRtkFixed:
      return 'R';
    case GnssFixQuality::kRtkFloat:
      return 'F';
    case GnssFixQuality::kDgps:
      return 'D';
    case GnssFixQuality::kGps:
    case GnssFixQuality::kPps:
      return 'A';
    case GnssFixQuality::kDeadReckoning:
      return 'E';
    case GnssFixQuality::kManual:
      return 'M';
    case GnssFixQuality::kSimulation:
      return 'S';
    case GnssFixQuality::kInvalid:
      return 'N';
  }
  return 'N';
}
// The date `days` days after `date` (proleptic Gregorian calendar), through a day count from
// 1 March of year 0, where the leap day ends a year.
NmeaDate AddDays(const NmeaDate& date, long long days) {
  const long long y = date.month <= 2 ? date.year - 1 : date.year;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const long long year_of_era = y - era * 400;
  const long long month_from_march = (date.month + 9) % 12;
  const long long day_of_year = (153 * month_from_march + 2) / 5 + date.day - 1;
  const long long day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  const long long n = era * 146097 + day_of_era + days;
  const long long era2 = (n >= 0 ? n : n - 146096) / 146097;
  const long long doe = n - era2 * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  NmeaDate out;
  out.day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  out.month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  out.year = static_cast<int>(yoe + era2 * 400 + (out.month <= 2 ? 1 : 0));
  return out;
}

}  // namespace

bool SimulatedGnssOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& msg) {
    if (why) *why = "SimulatedGnssOptions: " + msg;
    return false;
  };
  std::string datum_why;
  if (!datum.IsValid(&datum_why)) return fail("datum: " + datum_why);
  if (!antenna_in_base_m.allFinite()) return fail("antenna_in_base_m must be finite");
  if (!std::isfinite(antenna_up_m)) return fail("antenna_up_m must be finite");
  if (!std::isfinite(dual_antenna_heading_offset_rad)) return fail("dual_antenna_heading_offset_rad must be finite");
  for (const auto& [value, name] :
       {std::pair<double, const char*>{heading_noise_stddev_rad, "heading_noise_stddev_rad"},
        {rtk_fixed_stddev_m, "rtk_fixed_stddev_m"},
        {rtk_float_stddev_m, "rtk_float_stddev_m"},
        {dgps_stddev_m, "dgps_stddev_m"},
        {gps_stddev_m, "gps_stddev_m"},
        {velocity_noise_stddev_mps, "velocity_noise_stddev_mps"},
        {age_of_corrections_s, "age_of_corrections_s"}}) {
    if (!(std::isfinite(value) && value >= 0.0)) return fail(std::string(name) + " must be finite and >= 0");
  }
  if (!(dropout_probability >= 0.0 && dropout_probability <= 1.0)) return fail("dropout_probability must be in [0, 1]");
  if (!(byte_corruption_probability >= 0.0 && byte_corruption_probability <= 1.0)) {
    return fail("byte_corruption_probability must be in [0, 1]");
  }
  if (!QualityInRange(initial_fix_quality)) return fail("initial_fix_quality must be a GGA quality 0..8");
  double previous = -1e300;
  for (const FixChange& change : fix_schedule) {
    if (!std::isfinite(change.start_time_s) || change.start_time_s < previous) {
      return fail("fix_schedule start times must be finite and sorted");
    }
    if (!QualityInRange(change.quality)) return fail("fix_schedule qualities must be GGA qualities 0..8");
    previous = change.start_time_s;
  }
  for (const Outage& outage : outages) {
    if (!(std::isfinite(outage.start_time_s) && std::isfinite(outage.end_time_s) &&
          outage.end_time_s >= outage.start_time_s)) {
      return fail("outages must have finite start_time_s <= end_time_s");
    }
  }
  if (talker.size() != 2 || talker[0] < 'A' || talker[0] > 'Z' || talker[1] < 'A' || talker[1] > 'Z') {
    return fail("talker must be two upper-case letters");
  }
  if (satellites_used < 0 || satellites_used > 99) return fail("satellites_used must be in [0, 99]");
  if (!(hdop >= 0.0 && hdop <= 100.0)) return fail("hdop must be in [0, 100]");
  if (!(geoid_separation_m >= -200.0 && geoid_separation_m <= 200.0)) {
    return fail("geoid_separation_m must be in [-200, 200]");
  }
  if (!(utc_time_of_day_at_zero_s >= 0.0 && utc_time_of_day_at_zero_s < 86400.0)) {
    return fail("utc_time_of_day_at_zero_s must be in [0, 86400)");
  }
  if (!date.IsCalendarDate() || date.year < 1980 || date.year > 2079) {
    return fail("date must be a calendar date in 1980..2079");
  }
  return true;
}

namespace {
const SimulatedGnssOptions& Checked(const SimulatedGnssOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  return options;
}
}  // namespace

SimulatedGnssReceiver::SimulatedGnssReceiver() : SimulatedGnssReceiver(SimulatedGnssOptions()) {}

SimulatedGnssReceiver::SimulatedGnssReceiver(const SimulatedGnssOptions& options)
    : options_(Checked(options)), frame_(options.datum), rng_(options.seed) {}

GnssFixQuality SimulatedGnssReceiver::FixQualityAt(double time_s) const {
  GnssFixQuality quality = options_.initial_fix_quality;
  for (const auto& change : options_.fix_schedule) {
    if (change.start_time_s <= time_s) quality = change.quality;
  }
  return quality;
}

bool SimulatedGnssReceiver::InOutage(double time_s) const {
  for (const auto& outage : options_.outages) {
    if (time_s >= outage.start_time_s && time_s < outage.end_time_s) return true;
  }
  return false;
}

double SimulatedGnssReceiver::StddevFor(GnssFixQuality quality) const {
  switch (quality) {
    case GnssFixQuality::kRtkFixed:
      return options_.rtk_fixed_stddev_m;
    case GnssFixQuality::kRtkFloat:
      return options_.rtk_float_stddev_m;
    case GnssFixQuality::kDgps:
      return options_.dgps_stddev_m;
    default:
      return options_.gps_stddev_m;
  }
}

double SimulatedGnssReceiver::Gaussian(double stddev) {
  if (stddev <= 0.0) return 0.0;
  std::normal_distribution<double> normal(0.0, stddev);
  return normal(rng_);
}

void SimulatedGnssReceiver::Corrupt(std::string* sentence) {
  if (options_.byte_corruption_probability <= 0.0) return;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<int> bit(0, 6);
  for (char& c : *sentence) {
    if (uniform(rng_) < options_.byte_corruption_probability) {
      c = static_cast<char>(static_cast<unsigned char>(c) ^ (1u << bit(rng_)));
    }
  }
}

std::vector<std::string> SimulatedGnssReceiver::Sample(const rteb::Pose2& truth_in_map, double time_s) {
  std::vector<std::string> out;
  if (!std::isfinite(time_s) || !truth_in_map.IsFinite() || (has_previous_time_ && time_s < previous_time_s_)) {
    return out;
  }
  const Eigen::Vector2d antenna = truth_in_map.Transform(options_.antenna_in_base_m);
  std::optional<Eigen::Vector2d> velocity;
  if (previous_antenna_ && time_s > previous_time_s_) {
    velocity = (antenna - *previous_antenna_) / (time_s - previous_time_s_);
  }
  previous_antenna_ = antenna;
  previous_time_s_ = time_s;
  has_previous_time_ = true;

  if (InOutage(time_s)) return out;
  if (options_.dropout_probability > 0.0) {
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (uniform(rng_) < options_.dropout_probability) return out;
  }

  const GnssFixQuality quality = FixQualityAt(time_s);
  const bool has_fix = quality != GnssFixQuality::kInvalid;
  const double sigma = StddevFor(quality);
  // UTC time of day, and the date it falls on: a run that crosses midnight moves to the next.
  const double utc_since_start_day = options_.utc_time_of_day_at_zero_s + time_s;
  const double days_passed = std::floor(utc_since_start_day / 86400.0);
  const double utc = utc_since_start_day - 86400.0 * days_passed;

  std::optional<double> latitude, longitude, ellipsoidal_height;
  if (has_fix) {
    const Eigen::Vector3d enu(antenna.x() + Gaussian(sigma), antenna.y() + Gaussian(sigma),
                              options_.antenna_up_m + Gaussian(1.5 * sigma));
    const GeodeticPoint g = frame_.EnuToGeodetic(enu);
    latitude = g.latitude_deg;
    longitude = g.longitude_deg;
    ellipsoidal_height = g.height_m;
  }
  std::optional<double> speed, course;
  if (has_fix && velocity) {
    const Eigen::Vector2d v(velocity->x() + Gaussian(options_.velocity_noise_stddev_mps),
                            velocity->y() + Gaussian(options_.velocity_noise_stddev_mps));
    speed = v.norm();
    if (*speed > 0.0) course = YawToCompassDeg(std::atan2(v.y(), v.x()));
  }
  const bool differential = FixQualityRank(quality) >= FixQualityRank(GnssFixQuality::kDgps);

  auto emit = [this, &out](NmeaMessage message) {
    std::string s = EncodeNmeaSentence(NmeaSentence{options_.talker, std::move(message)});
    Corrupt(&s);
    out.push_back(std::move(s));
  };

  if (options_.emit_gga) {
    GgaSentence gga;
    gga.utc_time_s = utc;
    gga.latitude_deg = latitude;
    gga.longitude_deg = longitude;
    gga.fix_quality = quality;
    gga.satellites_used = has_fix ? options_.satellites_used : 0;
    if (has_fix) {
      gga.hdop = options_.hdop;
      gga.altitude_msl_m = *ellipsoidal_height - options_.geoid_separation_m;
      gga.geoid_separation_m = options_.geoid_separation_m;
    }
    if (differential) {
      gga.age_of_corrections_s = options_.age_of_corrections_s;
      gga.reference_station_id = 0;
    }
    emit(gga);
  }
  if (options_.emit_rmc) {
    RmcSentence rmc;
    rmc.utc_time_s = utc;
    rmc.status_valid = has_fix;
    rmc.latitude_deg = latitude;
    rmc.longitude_deg = longitude;
    rmc.speed_over_ground_mps = speed;
    rmc.course_over_ground_deg = course;
    rmc.date = AddDays(options_.date, static_cast<long long>(days_passed));
    rmc.mode = ModeFor(quality);
    emit(rmc);
  }
  if (options_.emit_vtg) {
    VtgSentence vtg;
    vtg.course_true_deg = course;
    vtg.speed_over_ground_mps = speed;
    vtg.mode = ModeFor(quality);
    emit(vtg);
  }
  if (options_.emit_gst && has_fix) {
    GstSentence gst;
    gst.utc_time_s = utc;
    gst.rms_residual = sigma;
    gst.semi_major_stddev_m = sigma;
    gst.semi_minor_stddev_m = sigma;
    gst.semi_major_orientation_deg = 0.0;
    gst.latitude_stddev_m = sigma;
    gst.longitude_stddev_m = sigma;
    gst.altitude_stddev_m = 1.5 * sigma;
    emit(gst);
  }
  if (options_.dual_antenna) {
    HdtSentence hdt;
    if (IsRtk(quality)) {
      const double baseline_yaw = truth_in_map.theta() + options_.dual_antenna_heading_offset_rad +
                                  Gaussian(options_.heading_noise_stddev_rad);
      hdt.heading_true_deg = YawToCompassDeg(baseline_yaw);
    }
    emit(hdt);
  }
  return out;
}

}  // namespace rteb::hal
