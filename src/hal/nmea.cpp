#include "rteb/hal/nmea.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace rteb::hal {

const char* ToString(GnssFixQuality quality) {
  switch (quality) {
    case GnssFixQuality::kInvalid:
      return "invalid";
    case GnssFixQuality::kGps:
      return "GPS";
    case GnssFixQuality::kDgps:
      return "DGPS";
    case GnssFixQuality::kPps:
      return "PPS";
    case GnssFixQuality::kRtkFixed:
      return "RTK fixed";
    case GnssFixQuality::kRtkFloat:
      return "RTK float";
    case GnssFixQuality::kDeadReckoning:
      return "dead reckoning";
    case GnssFixQuality::kManual:
      return "manual";
    case GnssFixQuality::kSimulation:
      return "simulation";
  }
  return "unknown";
}

int FixQualityRank(GnssFixQuality quality) {
  switch (quality) {
    case GnssFixQuality::kInvalid:
    case GnssFixQuality::kManual:
    case GnssFixQuality::kSimulation:
      return 0;
    case GnssFixQuality::kDeadReckoning:
      return 1;
    case GnssFixQuality::kGps:
    case GnssFixQuality::kPps:
      return 2;
    case GnssFixQuality::kDgps:
      return 3;
    case GnssFixQuality::kRtkFloat:
      return 4;
    case GnssFixQuality::kRtkFixed:
      return 5;
  }
  return 0;
}

const char* SentenceType(const NmeaMessage& message) {
  switch (message.index()) {
    case 0:
      return "GGA";
    case 1:
      return "RMC";
    case 2:
      return "VTG";
    case 3:
      return "GST";
    case 4:
      return "HDT";
    default:
      return "?";
  }
}

const char* ToString(NmeaStatus status) {
  switch (status) {
    case NmeaStatus::kOk:
      return "Ok";
    case NmeaStatus::kEmpty:
      return "Empty";
    case NmeaStatus::kTooLong:
      return "TooLong";
    case NmeaStatus::kMissingStart:
      return "MissingStart";
    case NmeaStatus::kInvalidCharacter:
      return "InvalidCharacter";
    case NmeaStatus::kMissingChecksum:
      return "MissingChecksum";
    case NmeaStatus::kMalformedChecksum:
      return "MalformedChecksum";
    case NmeaStatus::kChecksumMismatch:
      return "ChecksumMismatch";
    case NmeaStatus::kBadAddress:
      return "BadAddress";
    case NmeaStatus::kUnsupportedSentence:
      return "UnsupportedSentence";
    case NmeaStatus::kWrongFieldCount:
      return "WrongFieldCount";
    case NmeaStatus::kMissingField:
      return "MissingField";
    case NmeaStatus::kBadField:
      return "BadField";
    case NmeaStatus::kOutOfRange:
      return "OutOfRange";
    case NmeaStatus::kTruncated:
      return "Truncated";
  }
  return "Unknown";
}

bool NmeaParseOptions::IsValid(std::string* why) const {
  if (max_sentence_length < 16 || max_sentence_length > 4096) {
    if (why) *why = "NmeaParseOptions: max_sentence_length must be in [16, 4096]";
    return false;
  }
  return true;
}

std::uint8_t NmeaChecksum(std::string_view body) {
  std::uint8_t sum = 0;
  for (const char c : body) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsUpper(char c) { return c >= 'A' && c <= 'Z'; }
int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// A field quoted for an error message: at most 20 characters (the rest is elided), so that a
/// message stays short even for a hostile 4 kB line. Fields only contain printable ASCII here.
std::string Quote(std::string_view field) {
  constexpr std::size_t kMax = 20;
  if (field.size() <= kMax) return "'" + std::string(field) + "'";
  return "'" + std::string(field.substr(0, kMax)) + "...'";
}

/// A strict '.'-decimal: [+-]digits[.digits], or [+-].digits; at least one digit. Exponents,
/// "nan", "inf", hex and spaces are rejected. std::from_chars is locale-independent.
bool ParseDecimal(std::string_view s, double* out) {
  std::size_t i = 0;
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    i = 1;
  }
  std::size_t digits = 0;
  bool dot = false;
  for (std::size_t j = i; j < s.size(); ++j) {
    if (IsDigit(s[j])) {
      ++digits;
    } else if (s[j] == '.' && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  if (digits == 0) return false;
  double value = 0.0;
  const char* first = s.data() + i;
  const char* last = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::fixed);
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) return false;
  *out = negative ? -value : value;
  return true;
}

/// Up to 9 decimal digits, nothing else.
bool ParseUnsigned(std::string_view s, int* out) {
  if (s.empty() || s.size() > 9) return false;
  int value = 0;
  for (const char c : s) {
    if (!IsDigit(c)) return false;
    value = value * 10 + (c - '0');
  }
  *out = value;
  return true;
}

/// Reads the data fields of one sentence; the first failure is kept and every later read is a
/// no-op returning an empty value, so parsers read straight through and check `failed()` once.
class FieldReader {
 public:
  FieldReader(const char* type, const std::vector<std::string_view>& fields) : type_(type), fields_(fields) {}

  bool failed() const { return status_ != NmeaStatus::kOk; }
  NmeaParseResult Error() const {
    NmeaParseResult r;
    r.status = status_;
    r.message = message_;
    return r;
  }

  void Fail(NmeaStatus status, std::size_t index, const char* name, const std::string& what) {
    if (failed()) return;
    status_ = status;
    message_ = std::string(type_) + " field " + std::to_string(index) + " (" + name + "): " + what;
  }

  /// Data field `index`, 1-based after the address (the numbering of the NMEA tables).
  std::string_view Field(std::size_t index) const { return index < fields_.size() ? fields_[index] : std::string_view(); }

  std::optional<double> Number(std::size_t index, const char* name, double lo, double hi) {
    if (failed()) return std::nullopt;
    const std::string_view f = Field(index);
    if (f.empty()) return std::nullopt;
    double v = 0.0;
    if (!ParseDecimal(f, &v)) {
      Fail(NmeaStatus::kBadField, index, name, Quote(f) + " is not a decimal number");
      return std::nullopt;
    }
    if (!(v >= lo && v <= hi)) {
      Fail(NmeaStatus::kOutOfRange, index, name,
           Quote(f) + " is outside [" + ToText(lo) + ", " + ToText(hi) + "]");
      return std::nullopt;
    }
    return v;
  }

  std::optional<int> Integer(std::size_t index, const char* name, int lo, int hi) {
    if (failed()) return std::nullopt;
    const std::string_view f = Field(index);
    if (f.empty()) return std::nullopt;
    int v = 0;
    if (!ParseUnsigned(f, &v)) {
      Fail(NmeaStatus::kBadField, index, name, Quote(f) + " is not an unsigned integer");
      return std::nullopt;
    }
    if (v < lo || v > hi) {
      Fail(NmeaStatus::kOutOfRange, index, name,
           Quote(f) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return std::nullopt;
    }
    return v;
  }

  /// One character out of `allowed`; empty field -> nullopt.
  std::optional<char> Letter(std::size_t index, const char* name, std::string_view allowed) {
    if (failed()) return std::nullopt;
    const std::string_view f = Field(index);
    if (f.empty()) return std::nullopt;
    if (f.size() != 1 || allowed.find(f[0]) == std::string_view::npos) {
      Fail(NmeaStatus::kBadField, index, name, Quote(f) + " is not one of '" + std::string(allowed) + "'");
      return std::nullopt;
    }
    return f[0];
  }

  /// A unit letter that must be `unit` when present, and present when `value_present`.
  void Unit(std::size_t index, const char* name, char unit, bool value_present) {
    const std::optional<char> u = Letter(index, name, std::string_view(&unit, 1));
    if (!failed() && value_present && !u) {
      Fail(NmeaStatus::kMissingField, index, name, std::string("unit '") + unit + "' missing after a value");
    }
  }

  /// hhmmss[.sss] -> seconds since midnight.
  std::optional<double> Time(std::size_t index) {
    if (failed()) return std::nullopt;
    const std::string_view f = Field(index);
    if (f.empty()) return std::nullopt;
    bool ok = f.size() >= 6;
    for (std::size_t i = 0; ok && i < 6; ++i) ok = IsDigit(f[i]);
    if (ok && f.size() > 6) {
      ok = f[6] == '.';
      for (std::size_t i = 7; ok && i < f.size(); ++i) ok = IsDigit(f[i]);
    }
    if (!ok) {
      Fail(NmeaStatus::kBadField, index, "UTC time", Quote(f) + " is not hhmmss[.ss]");
      return std::nullopt;
    }
    const int hh = (f[0] - '0') * 10 + (f[1] - '0');
    const int mm = (f[2] - '0') * 10 + (f[3] - '0');
    double ss = 0.0;
    if (!ParseDecimal(f.substr(4), &ss)) {
      Fail(NmeaStatus::kBadField, index, "UTC time", Quote(f) + " has unreadable seconds");
      return std::nullopt;
    }
    // A leap second (second 60) can only be the last of a UTC day.
    const bool leap_second_allowed = hh == 23 && mm == 59;
    if (hh > 23 || mm > 59 || ss >= (leap_second_allowed ? 61.0 : 60.0)) {
      Fail(NmeaStatus::kOutOfRange, index, "UTC time", Quote(f) + " is not a time of day");
      return std::nullopt;
    }
    return hh * 3600.0 + mm * 60.0 + ss;
  }

  /// ddmmyy.
  std::optional<NmeaDate> Date(std::size_t index) {
    if (failed()) return std::nullopt;
    const std::string_view f = Field(index);
    if (f.empty()) return std::nullopt;
    bool ok = f.size() == 6;
    for (std::size_t i = 0; ok && i < 6; ++i) ok = IsDigit(f[i]);
    if (!ok) {
      Fail(NmeaStatus::kBadField, index, "date", Quote(f) + " is not ddmmyy");
      return std::nullopt;
    }
    NmeaDate d;
    d.day = (f[0] - '0') * 10 + (f[1] - '0');
    d.month = (f[2] - '0') * 10 + (f[3] - '0');
    const int yy = (f[4] - '0') * 10 + (f[5] - '0');
    d.year = yy < 80 ? 2000 + yy : 1900 + yy;
    if (!d.IsCalendarDate()) {
      Fail(NmeaStatus::kOutOfRange, index, "date", Quote(f) + " is not a calendar date");
      return std::nullopt;
    }
    return d;
  }

  /// (d)ddmm.mmmm plus hemisphere -> signed degrees. Both fields empty -> nullopt.
  std::optional<double> Coordinate(std::size_t index, bool latitude) {
    if (failed()) return std::nullopt;
    const char* name = latitude ? "latitude" : "longitude";
    const std::string_view value = Field(index);
    const std::string_view hemisphere = Field(index + 1);
    if (value.empty() && hemisphere.empty()) return std::nullopt;
    if (value.empty() || hemisphere.empty()) {
      Fail(NmeaStatus::kMissingField, value.empty() ? index : index + 1, name,
           "value and hemisphere must both be present or both empty");
      return std::nullopt;
    }
    const std::size_t dot = value.find('.');
    const std::size_t int_digits = dot == std::string_view::npos ? value.size() : dot;
    // The degrees have a fixed width (dd, ddd): a coordinate missing a digit would otherwise
    // read as a different place (807.038 as 8 deg 07' instead of 48 deg 07').
    const std::size_t degree_digits = latitude ? 2 : 3;
    bool ok = int_digits == degree_digits + 2;
    for (std::size_t i = 0; ok && i < int_digits; ++i) ok = IsDigit(value[i]);
    double minutes = 0.0;
    ok = ok && ParseDecimal(value.substr(int_digits - 2), &minutes);
    if (!ok) {
      Fail(NmeaStatus::kBadField, index, name,
           Quote(value) + (latitude ? " is not ddmm.mmmm" : " is not dddmm.mmmm"));
      return std::nullopt;
    }
    int degrees = 0;
    for (std::size_t i = 0; i + 2 < int_digits; ++i) degrees = degrees * 10 + (value[i] - '0');
    const double limit = latitude ? 90.0 : 180.0;
    const double total = degrees + minutes / 60.0;
    if (minutes >= 60.0 || total > limit) {
      Fail(NmeaStatus::kOutOfRange, index, name, Quote(value) + " is outside its range");
      return std::nullopt;
    }
    const char positive = latitude ? 'N' : 'E';
    const char negative = latitude ? 'S' : 'W';
    if (hemisphere.size() != 1 || (hemisphere[0] != positive && hemisphere[0] != negative)) {
      Fail(NmeaStatus::kBadField, index + 1, "hemisphere",
           Quote(hemisphere) + " is not '" + positive + "' or '" + negative + "'");
      return std::nullopt;
    }
    return hemisphere[0] == negative ? -total : total;
  }

 private:
  static std::string ToText(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("?");
  }

  const char* type_;
  const std::vector<std::string_view>& fields_;
  NmeaStatus status_ = NmeaStatus::kOk;
  std::string message_;
};

NmeaParseResult Failure(NmeaStatus status, std::string message) {
  NmeaParseResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

NmeaParseResult Success(std::string talker, NmeaMessage message) {
  NmeaParseResult r;
  r.status = NmeaStatus::kOk;
  r.sentence = NmeaSentence{std::move(talker), std::move(message)};
  return r;
}

constexpr double kMaxSpeedKnots = 10000.0;
constexpr double kMaxSigmaM = 1e6;

NmeaParseResult CountError(const char* type, std::size_t got, const char* expected) {
  return Failure(NmeaStatus::kWrongFieldCount, std::string(type) + ": " + std::to_string(got) +
                                                   " data fields, expected " + expected);
}

NmeaParseResult ParseGga(const std::string& talker, const std::vector<std::string_view>& f) {
  if (f.size() != 15) return CountError("GGA", f.size() - 1, "14");
  FieldReader r("GGA", f);
  GgaSentence s;
  s.utc_time_s = r.Time(1);
  s.latitude_deg = r.Coordinate(2, true);
  s.longitude_deg = r.Coordinate(4, false);
  const std::optional<int> quality = r.Integer(6, "fix quality", 0, 8);
  if (!r.failed() && !quality) r.Fail(NmeaStatus::kMissingField, 6, "fix quality", "empty");
  s.satellites_used = r.Integer(7, "satellites used", 0, 99);
  s.hdop = r.Number(8, "HDOP", 0.0, 100.0);
  s.altitude_msl_m = r.Number(9, "altitude", -1e4, 1e5);
  r.Unit(10, "altitude unit", 'M', s.altitude_msl_m.has_value());
  s.geoid_separation_m = r.Number(11, "geoid separation", -200.0, 200.0);
  r.Unit(12, "geoid separation unit", 'M', s.geoid_separation_m.has_value());
  s.age_of_corrections_s = r.Number(13, "age of corrections", 0.0, 1e5);
  s.reference_station_id = r.Integer(14, "reference station id", 0, 1023);
  if (r.failed()) return r.Error();
  s.fix_quality = static_cast<GnssFixQuality>(*quality);
  if (s.fix_quality != GnssFixQuality::kInvalid && !(s.latitude_deg && s.longitude_deg)) {
    return Failure(NmeaStatus::kMissingField, std::string("GGA fields 2-5 (position): empty, but fix quality is ") +
                                                  ToString(s.fix_quality));
  }
  if (s.latitude_deg.has_value() != s.longitude_deg.has_value()) {
    return Failure(NmeaStatus::kMissingField, "GGA fields 2-5 (position): latitude and longitude must both be present");
  }
  return Success(talker, s);
}

NmeaParseResult ParseRmc(const std::string& talker, const std::vector<std::string_view>& f) {
  if (f.size() < 12 || f.size() > 14) return CountError("RMC", f.size() - 1, "11 to 13");
  FieldReader r("RMC", f);
  RmcSentence s;
  s.utc_time_s = r.Time(1);
  const std::optional<char> status = r.Letter(2, "status", "AV");
  if (!r.failed() && !status) r.Fail(NmeaStatus::kMissingField, 2, "status", "empty");
  s.status_valid = status.value_or('V') == 'A';
  s.latitude_deg = r.Coordinate(3, true);
  s.longitude_deg = r.Coordinate(5, false);
  const std::optional<double> knots = r.Number(7, "speed over ground", 0.0, kMaxSpeedKnots);
  if (knots) s.speed_over_ground_mps = *knots * kMetresPerSecondPerKnot;
  s.course_over_ground_deg = r.Number(8, "course over ground", 0.0, 360.0);
  s.date = r.Date(9);
  const std::optional<double> variation = r.Number(10, "magnetic variation", 0.0, 180.0);
  const std::optional<char> variation_sign = r.Letter(11, "magnetic variation direction", "EW");
  if (!r.failed() && variation && !variation_sign) {
    r.Fail(NmeaStatus::kMissingField, 11, "magnetic variation direction", "empty after a variation");
  }
  if (variation) s.magnetic_variation_deg = variation_sign.value_or('E') == 'W' ? -*variation : *variation;
  if (f.size() >= 13) s.mode = r.Letter(12, "mode", "ADEFMNPRS");
  if (f.size() >= 14) r.Letter(13, "navigational status", "ASCUV");
  if (r.failed()) return r.Error();
  if (s.latitude_deg.has_value() != s.longitude_deg.has_value()) {
    return Failure(NmeaStatus::kMissingField, "RMC fields 3-6 (position): latitude and longitude must both be present");
  }
  return Success(talker, s);
}

NmeaParseResult ParseVtg(const std::string& talker, const std::vector<std::string_view>& f) {
  if (f.size() != 9 && f.size() != 10) return CountError("VTG", f.size() - 1, "8 or 9");
  FieldReader r("VTG", f);
  VtgSentence s;
  s.course_true_deg = r.Number(1, "course true", 0.0, 360.0);
  r.Unit(2, "course true reference", 'T', s.course_true_deg.has_value());
  s.course_magnetic_deg = r.Number(3, "course magnetic", 0.0, 360.0);
  r.Unit(4, "course magnetic reference", 'M', s.course_magnetic_deg.has_value());
  const std::optional<double> knots = r.Number(5, "speed knots", 0.0, kMaxSpeedKnots);
  r.Unit(6, "speed knots unit", 'N', knots.has_value());
  const std::optional<double> kph = r.Number(7, "speed km/h", 0.0, kMaxSpeedKnots * 1.852);
  r.Unit(8, "speed km/h unit", 'K', kph.has_value());
  if (f.size() == 10) s.mode = r.Letter(9, "mode", "ADEFMNPRS");
  if (r.failed()) return r.Error();
  if (knots) {
    s.speed_over_ground_mps = *knots * kMetresPerSecondPerKnot;
  } else if (kph) {
    s.speed_over_ground_mps = *kph / 3.6;
  }
  return Success(talker, s);
}

NmeaParseResult ParseGst(const std::string& talker, const std::vector<std::string_view>& f) {
  if (f.size() != 9) return CountError("GST", f.size() - 1, "8");
  FieldReader r("GST", f);
  GstSentence s;
  s.utc_time_s = r.Time(1);
  s.rms_residual = r.Number(2, "RMS residual", 0.0, kMaxSigmaM);
  s.semi_major_stddev_m = r.Number(3, "semi-major sigma", 0.0, kMaxSigmaM);
  s.semi_minor_stddev_m = r.Number(4, "semi-minor sigma", 0.0, kMaxSigmaM);
  s.semi_major_orientation_deg = r.Number(5, "semi-major orientation", -360.0, 360.0);
  s.latitude_stddev_m = r.Number(6, "latitude sigma", 0.0, kMaxSigmaM);
  s.longitude_stddev_m = r.Number(7, "longitude sigma", 0.0, kMaxSigmaM);
  s.altitude_stddev_m = r.Number(8, "altitude sigma", 0.0, kMaxSigmaM);
  if (r.failed()) return r.Error();
  return Success(talker, s);
}

NmeaParseResult ParseHdt(const std::string& talker, const std::vector<std::string_view>& f) {
  if (f.size() != 3) return CountError("HDT", f.size() - 1, "2");
  FieldReader r("HDT", f);
  HdtSentence s;
  s.heading_true_deg = r.Number(1, "heading", 0.0, 360.0);
  const std::optional<char> ref = r.Letter(2, "heading reference", "T");
  if (!r.failed() && !ref) r.Fail(NmeaStatus::kMissingField, 2, "heading reference", "empty");
  if (r.failed()) return r.Error();
  return Success(talker, s);
}

}  // namespace

NmeaParseResult ParseNmeaSentence(std::string_view line, const NmeaParseOptions& options) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  if (line.empty()) return Failure(NmeaStatus::kEmpty, "empty line");
  if (line.size() > options.max_sentence_length) {
    return Failure(NmeaStatus::kTooLong, std::to_string(line.size()) + " characters, more than the limit of " +
                                             std::to_string(options.max_sentence_length));
  }
  if (line[0] != '$') {
    return Failure(NmeaStatus::kMissingStart, "a sentence must start with '$'");
  }
  std::size_t star = std::string_view::npos;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 || c > 0x7e || c == '$' || (c == '*' && star != std::string_view::npos)) {
      return Failure(NmeaStatus::kInvalidCharacter,
                     "character " + std::to_string(static_cast<int>(c)) + " at position " + std::to_string(i) +
                         " is not allowed in a sentence");
    }
    if (c == '*') star = i;
  }
  std::string_view body = line.substr(1);
  if (star != std::string_view::npos) {
    body = line.substr(1, star - 1);
    const std::string_view hex = line.substr(star + 1);
    if (hex.size() != 2 || HexValue(hex[0]) < 0 || HexValue(hex[1]) < 0) {
      return Failure(NmeaStatus::kMalformedChecksum, "'*' must be followed by exactly two hex digits");
    }
    const int expected = HexValue(hex[0]) * 16 + HexValue(hex[1]);
    const int actual = NmeaChecksum(body);
    if (expected != actual) {
      char computed[3] = {"0123456789ABCDEF"[actual >> 4], "0123456789ABCDEF"[actual & 15], '\0'};
      return Failure(NmeaStatus::kChecksumMismatch,
                     "checksum *" + std::string(hex) + " does not match the computed *" + computed);
    }
  } else if (options.require_checksum) {
    return Failure(NmeaStatus::kMissingChecksum, "no '*hh' checksum");
  }

  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= body.size(); ++i) {
    if (i == body.size() || body[i] == ',') {
      fields.push_back(body.substr(start, i - start));
      start = i + 1;
    }
  }
  const std::string_view address = fields[0];
  if (!address.empty() && address[0] == 'P') {
    return Failure(NmeaStatus::kUnsupportedSentence, "proprietary sentence " + Quote(address));
  }
  bool address_ok = address.size() == 5;
  for (std::size_t i = 0; address_ok && i < 5; ++i) address_ok = IsUpper(address[i]);
  if (!address_ok) {
    return Failure(NmeaStatus::kBadAddress,
                   "address " + Quote(address) + " is not a two-letter talker and a three-letter type");
  }
  const std::string talker(address.substr(0, 2));
  const std::string_view type = address.substr(2);
  if (type == "GGA") return ParseGga(talker, fields);
  if (type == "RMC") return ParseRmc(talker, fields);
  if (type == "VTG") return ParseVtg(talker, fields);
  if (type == "GST") return ParseGst(talker, fields);
  if (type == "HDT") return ParseHdt(talker, fields);
  return Failure(NmeaStatus::kUnsupportedSentence, "sentence type " + Quote(type) + " is not parsed");
}

// ---------------------------------------------------------------------------------------------
// Encoding

namespace {

void AppendPadded(std::string* out, long long value, int width) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  const int length = static_cast<int>(r.ptr - buf);
  for (int i = length; i < width; ++i) out->push_back('0');
  out->append(buf, r.ptr);
}

void AppendFixed(std::string* out, const std::optional<double>& value, int decimals) {
  if (!value || !std::isfinite(*value)) return;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), *value, std::chars_format::fixed, decimals);
  if (r.ec == std::errc()) out->append(buf, r.ptr);
}

void AppendTime(std::string* out, const std::optional<double>& seconds) {
  if (!seconds || !std::isfinite(*seconds)) return;
  // A time of day [0, 86401), the leap second included, is written as itself; rounding to the
  // centisecond never carries it into the next day (whose date the sentence does not carry).
  // Anything else is first wrapped into [0, 86400).
  constexpr long long kDay = 8640000;  // centiseconds
  const double t = *seconds;
  long long cs;
  if (t >= 0.0 && t < 86400.0) {
    cs = std::min(std::llround(t * 100.0), kDay - 1);
  } else if (t >= 86400.0 && t < 86401.0) {
    cs = std::min(std::llround(t * 100.0), kDay + 99);
  } else {
    cs = std::min(std::llround(std::fmod(std::fmod(t, 86400.0) + 86400.0, 86400.0) * 100.0), kDay - 1);
  }
  const bool leap_second = cs >= kDay;
  const long long in_minute = leap_second ? cs - kDay + 6000 : cs % 6000;  // 60.xx in a leap second
  const long long minutes = leap_second ? 23 * 60 + 59 : cs / 6000;
  AppendPadded(out, minutes / 60, 2);
  AppendPadded(out, minutes % 60, 2);
  AppendPadded(out, in_minute / 100, 2);
  out->push_back('.');
  AppendPadded(out, in_minute % 100, 2);
}

void AppendCoordinate(std::string* out, const std::optional<double>& degrees, bool latitude) {
  const double limit = latitude ? 90.0 : 180.0;
  if (!degrees || !std::isfinite(*degrees) || std::abs(*degrees) > limit) {
    out->append(",");
    return;
  }
  constexpr long long kUnitsPerMinute = 10000000;  // 1e-7 arc-minutes
  constexpr long long kUnitsPerDegree = 60 * kUnitsPerMinute;
  const long long total = std::llround(std::abs(*degrees) * static_cast<double>(kUnitsPerDegree));
  AppendPadded(out, total / kUnitsPerDegree, latitude ? 2 : 3);
  const long long rest = total % kUnitsPerDegree;
  AppendPadded(out, rest / kUnitsPerMinute, 2);
  out->push_back('.');
  AppendPadded(out, rest % kUnitsPerMinute, 7);
  out->push_back(',');
  out->push_back(*degrees < 0.0 ? (latitude ? 'S' : 'W') : (latitude ? 'N' : 'E'));
}

template <typename T>
void AppendInteger(std::string* out, const std::optional<T>& value, int width) {
  if (value) AppendPadded(out, static_cast<long long>(*value), width);
}

void AppendChar(std::string* out, const std::optional<char>& c) {
  if (c) out->push_back(*c);
}

std::optional<double> ToKnots(const std::optional<double>& mps) {
  if (!mps) return std::nullopt;
  return *mps / kMetresPerSecondPerKnot;
}

void EncodeBody(const GgaSentence& s, std::string* out) {
  AppendTime(out, s.utc_time_s);
  out->push_back(',');
  AppendCoordinate(out, s.latitude_deg, true);
  out->push_back(',');
  AppendCoordinate(out, s.longitude_deg, false);
  out->push_back(',');
  AppendPadded(out, static_cast<int>(s.fix_quality), 1);
  out->push_back(',');
  AppendInteger(out, s.satellites_used, 2);
  out->push_back(',');
  AppendFixed(out, s.hdop, 2);
  out->push_back(',');
  AppendFixed(out, s.altitude_msl_m, 3);
  out->append(s.altitude_msl_m ? ",M," : ",,");
  AppendFixed(out, s.geoid_separation_m, 3);
  out->append(s.geoid_separation_m ? ",M," : ",,");
  AppendFixed(out, s.age_of_corrections_s, 1);
  out->push_back(',');
  AppendInteger(out, s.reference_station_id, 4);
}

void EncodeBody(const RmcSentence& s, std::string* out) {
  AppendTime(out, s.utc_time_s);
  out->append(s.status_valid ? ",A," : ",V,");
  AppendCoordinate(out, s.latitude_deg, true);
  out->push_back(',');
  AppendCoordinate(out, s.longitude_deg, false);
  out->push_back(',');
  AppendFixed(out, ToKnots(s.speed_over_ground_mps), 3);
  out->push_back(',');
  AppendFixed(out, s.course_over_ground_deg, 3);
  out->push_back(',');
  if (s.date) {
    AppendPadded(out, s.date->day, 2);
    AppendPadded(out, s.date->month, 2);
    AppendPadded(out, ((s.date->year % 100) + 100) % 100, 2);
  }
  out->push_back(',');
  if (s.magnetic_variation_deg) {
    AppendFixed(out, std::abs(*s.magnetic_variation_deg), 1);
    out->append(*s.magnetic_variation_deg < 0.0 ? ",W" : ",E");
  } else {
    out->push_back(',');
  }
  if (s.mode) {
    out->push_back(',');
    out->push_back(*s.mode);
  }
}

void EncodeBody(const VtgSentence& s, std::string* out) {
  AppendFixed(out, s.course_true_deg, 3);
  out->append(",T,");
  AppendFixed(out, s.course_magnetic_deg, 3);
  out->append(",M,");
  AppendFixed(out, ToKnots(s.speed_over_ground_mps), 3);
  out->append(",N,");
  if (s.speed_over_ground_mps) AppendFixed(out, *s.speed_over_ground_mps * 3.6, 3);
  out->append(",K");
  if (s.mode) {
    out->push_back(',');
    AppendChar(out, s.mode);
  }
}

void EncodeBody(const GstSentence& s, std::string* out) {
  AppendTime(out, s.utc_time_s);
  for (const std::optional<double>* v :
       {&s.rms_residual, &s.semi_major_stddev_m, &s.semi_minor_stddev_m, &s.semi_major_orientation_deg,
        &s.latitude_stddev_m, &s.longitude_stddev_m, &s.altitude_stddev_m}) {
    out->push_back(',');
    AppendFixed(out, *v, 3);
  }
}

void EncodeBody(const HdtSentence& s, std::string* out) {
  AppendFixed(out, s.heading_true_deg, 3);
  out->append(",T");
}

}  // namespace

std::string EncodeNmeaSentence(const NmeaSentence& sentence) {
  const bool talker_ok = sentence.talker.size() == 2 && IsUpper(sentence.talker[0]) && IsUpper(sentence.talker[1]);
  std::string body = talker_ok ? sentence.talker : std::string("GN");
  body += SentenceType(sentence.message);
  body.push_back(',');
  std::visit([&body](const auto& message) { EncodeBody(message, &body); }, sentence.message);
  const std::uint8_t sum = NmeaChecksum(body);
  std::string out;
  out.reserve(body.size() + 6);
  out.push_back('$');
  out += body;
  out.push_back('*');
  out.push_back("0123456789ABCDEF"[sum >> 4]);
  out.push_back("0123456789ABCDEF"[sum & 15]);
  out += "\r\n";
  return out;
}

}  // namespace rteb::hal
