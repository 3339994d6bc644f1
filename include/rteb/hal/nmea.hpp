#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "rteb/hal/export.hpp"

namespace rteb::hal {

/// GGA fix quality indicator (NMEA 0183 GGA field 6).
enum class GnssFixQuality : std::uint8_t {
  kInvalid = 0,
  kGps = 1,
  kDgps = 2,
  kPps = 3,
  kRtkFixed = 4,
  kRtkFloat = 5,
  kDeadReckoning = 6,
  kManual = 7,
  kSimulation = 8,
};

/// "invalid", "GPS", "DGPS", "PPS", "RTK fixed", "RTK float", "dead reckoning", "manual",
/// "simulation".
RTEB_HAL_EXPORT const char* ToString(GnssFixQuality quality);

/// An order on fix qualities by how much a position can be trusted, since the numeric codes are
/// not ordered (4 = RTK fixed is better than 5 = RTK float): invalid, manual and simulation 0;
/// dead reckoning 1; GPS and PPS 2; DGPS 3; RTK float 4; RTK fixed 5.
RTEB_HAL_EXPORT int FixQualityRank(GnssFixQuality quality);

/// True when `quality` is at least as good as `minimum` in `FixQualityRank` order.
inline bool MeetsFixQuality(GnssFixQuality quality, GnssFixQuality minimum) {
  return FixQualityRank(quality) >= FixQualityRank(minimum);
}

/// A UTC calendar date (RMC field 9).
struct NmeaDate {
  int day = 1;    ///< 1..31
  int month = 1;  ///< 1..12
  int year = 2000;  ///< four digits; two-digit years yy map to 2000 + yy when yy < 80, else 1900 + yy.

  /// True for a day that exists in the Gregorian calendar (no 30 February, 29 February only in
  /// leap years).
  bool IsCalendarDate() const {
    static constexpr int kDaysInMonth[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (month < 1 || month > 12 || day < 1) return false;
    const bool leap_year = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    return day <= kDaysInMonth[month - 1] + (month == 2 && leap_year ? 1 : 0);
  }
};

/// GGA: position fix data. Latitude and longitude are geodetic WGS-84 degrees (north and east
/// positive); the ellipsoidal height is altitude_msl_m + geoid_separation_m.
struct GgaSentence {
  /// Seconds since UTC midnight, [0, 86401) (leap second allowed); empty when the field is empty.
  std::optional<double> utc_time_s;
  /// Degrees in [-90, 90]; empty together with longitude when the receiver has no position
  /// (only allowed with fix quality 0).
  std::optional<double> latitude_deg;
  /// Degrees in [-180, 180].
  std::optional<double> longitude_deg;
  GnssFixQuality fix_quality = GnssFixQuality::kInvalid;
  /// Satellites used in the solution, 0..99.
  std::optional<int> satellites_used;
  /// Horizontal dilution of precision (>= 0, dimensionless).
  std::optional<double> hdop;
  /// Antenna altitude above mean sea level (the geoid), metres.
  std::optional<double> altitude_msl_m;
  /// Geoid height above the WGS-84 ellipsoid, metres.
  std::optional<double> geoid_separation_m;
  /// Age of the differential (RTK) corrections, seconds (>= 0).
  std::optional<double> age_of_corrections_s;
  /// Differential reference station id, 0..1023.
  std::optional<int> reference_station_id;
};

/// RMC: recommended minimum data (position, speed and course over ground, date).
struct RmcSentence {
  std::optional<double> utc_time_s;
  /// Status field: true for 'A' (valid), false for 'V' (warning: do not use).
  bool status_valid = false;
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  /// Speed over ground, m/s (converted from knots).
  std::optional<double> speed_over_ground_mps;
  /// Course over ground, degrees clockwise from true north, [0, 360].
  std::optional<double> course_over_ground_deg;
  std::optional<NmeaDate> date;
  /// Magnetic variation, degrees, east positive.
  std::optional<double> magnetic_variation_deg;
  /// FAA mode indicator (NMEA 2.3+): 'A' autonomous, 'D' differential, 'F' RTK float,
  /// 'R' RTK fixed, 'E' estimated, 'M' manual, 'S' simulator, 'N' not valid; empty before 2.3.
  std::optional<char> mode;

  /// True when the status is 'A' and the mode (if any) is not 'N' (not valid).
  bool IsValid() const { return status_valid && (!mode || *mode != 'N'); }
};

/// VTG: course and speed over ground.
struct VtgSentence {
  /// Course over ground, degrees clockwise from true north, [0, 360].
  std::optional<double> course_true_deg;
  /// Course over ground, degrees from magnetic north, [0, 360].
  std::optional<double> course_magnetic_deg;
  /// Speed over ground, m/s: from the knots field, or from the km/h field when knots are empty.
  std::optional<double> speed_over_ground_mps;
  /// FAA mode indicator as in `RmcSentence::mode`.
  std::optional<char> mode;

  /// True when the mode (if any) is not 'N' (not valid).
  bool IsValid() const { return !mode || *mode != 'N'; }
};

/// GST: pseudorange error statistics, 1-sigma, metres.
struct GstSentence {
  std::optional<double> utc_time_s;
  /// RMS of the pseudorange residuals (>= 0).
  std::optional<double> rms_residual;
  /// 1-sigma semi-major axis of the horizontal error ellipse, metres (>= 0).
  std::optional<double> semi_major_stddev_m;
  /// 1-sigma semi-minor axis, metres (>= 0).
  std::optional<double> semi_minor_stddev_m;
  /// Orientation of the semi-major axis, degrees clockwise from true north, [-360, 360].
  std::optional<double> semi_major_orientation_deg;
  /// 1-sigma latitude (north) error, metres (>= 0).
  std::optional<double> latitude_stddev_m;
  /// 1-sigma longitude (east) error, metres (>= 0).
  std::optional<double> longitude_stddev_m;
  /// 1-sigma altitude error, metres (>= 0).
  std::optional<double> altitude_stddev_m;
};

/// HDT: true heading, e.g. of a dual-antenna receiver's baseline.
struct HdtSentence {
  /// Degrees clockwise from true north, [0, 360]; empty when the receiver has no heading.
  std::optional<double> heading_true_deg;
};

/// One of the supported sentence bodies.
using NmeaMessage = std::variant<GgaSentence, RmcSentence, VtgSentence, GstSentence, HdtSentence>;

/// A parsed sentence: the talker id and the body.
struct NmeaSentence {
  /// Two upper-case letters: "GP" (GPS), "GN" (multi-constellation), "GL", "GA", "GB", "GQ"...
  std::string talker = "GN";
  NmeaMessage message;
};

/// The three-letter type of a message: "GGA", "RMC", "VTG", "GST" or "HDT".
RTEB_HAL_EXPORT const char* SentenceType(const NmeaMessage& message);

/// Why a line did not parse.
enum class NmeaStatus {
  kOk,
  /// Nothing but line terminators.
  kEmpty,
  /// Longer than `NmeaParseOptions::max_sentence_length`.
  kTooLong,
  /// Does not start with '$'.
  kMissingStart,
  /// A byte outside printable ASCII, or a '$' or '*' in the body.
  kInvalidCharacter,
  /// No '*hh' and a checksum is required.
  kMissingChecksum,
  /// '*' not followed by exactly two hex digits.
  kMalformedChecksum,
  /// The XOR checksum does not match.
  kChecksumMismatch,
  /// The address field is not two upper-case talker letters plus a three-letter type.
  kBadAddress,
  /// A well-formed sentence of a type this parser does not read (GSV, GSA, proprietary...).
  kUnsupportedSentence,
  /// The number of fields does not match the sentence type.
  kWrongFieldCount,
  /// A required field is empty.
  kMissingField,
  /// A field that should be a number, a letter or a time is not.
  kBadField,
  /// A number outside its physical range (latitude > 90, minutes >= 60, negative speed...).
  kOutOfRange,
  /// The stream reader saw a new '$' before the line ended: the sentence was cut short.
  kTruncated,
};

/// The enumerator name without the leading k, e.g. "ChecksumMismatch".
RTEB_HAL_EXPORT const char* ToString(NmeaStatus status);

/// The result of parsing one line: a sentence, or a status and a message that names the field.
struct NmeaParseResult {
  NmeaStatus status = NmeaStatus::kEmpty;
  /// Empty when ok; otherwise what was wrong, naming the sentence type and field.
  std::string message;
  /// Set exactly when status == kOk.
  std::optional<NmeaSentence> sentence;

  bool ok() const { return status == NmeaStatus::kOk; }
};

/// Parser settings.
struct NmeaParseOptions {
  /// Reject sentences without a '*hh' checksum. NMEA 0183 makes it optional for a few old
  /// sentences, but every RTK receiver sends it, and without it a corrupted byte goes unnoticed.
  bool require_checksum = true;
  /// Longest accepted sentence, characters from '$' through the checksum, line terminator
  /// excluded. NMEA 0183 caps it at 79 (82 with CR LF), but high-precision receivers exceed that
  /// with extra decimals, so the default leaves room. In [16, 4096].
  std::size_t max_sentence_length = 120;

  /// True when every field is inside its bound; otherwise `why` (if not null) names the field.
  RTEB_HAL_EXPORT bool IsValid(std::string* why) const;
};

/// The NMEA checksum: XOR of every byte of `body` (the text between '$' and '*').
RTEB_HAL_EXPORT std::uint8_t NmeaChecksum(std::string_view body);

/// Parses one NMEA 0183 sentence (trailing CR/LF allowed). Any talker id; GGA, RMC, VTG, GST and
/// HDT bodies. Never throws, never reads outside `line`; locale-independent (numbers are parsed
/// as '.'-decimals, exponents, "nan" and "inf" are rejected). Thread-safe (no shared state).
RTEB_HAL_EXPORT NmeaParseResult ParseNmeaSentence(std::string_view line, const NmeaParseOptions& options = {});

/// Encodes a sentence as "$<talker><type>,...*hh\r\n" (empty optionals give empty fields), with
/// fixed decimals: time to 0.01 s, latitude/longitude to 1e-7 arc-minutes (~0.2 mm), heights,
/// sigmas and speeds to 1 mm (/s), courses and headings to 0.001 deg. Locale-independent.
/// Used by the simulated receiver; `ParseNmeaSentence(EncodeNmeaSentence(s))` reproduces `s` to
/// those decimals. A talker that is not two upper-case letters is replaced by "GN".
RTEB_HAL_EXPORT std::string EncodeNmeaSentence(const NmeaSentence& sentence);

/// Knots to m/s (1 knot = 1852 m / 3600 s, exact).
inline constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;

}  // namespace rteb::hal
