// libFuzzer target: arbitrary bytes through the NMEA parser, the stream reader (in chunks whose
// size the first byte picks) and the RTK-GPS localiser. Besides crashes and sanitizer reports it
// traps on broken invariants: a result is ok exactly when it has a sentence, errors carry a
// message, every parsed sentence re-encodes to a sentence that parses again as the same type,
// an ok pose is finite, and the reader's byte counter matches the input. Built only with clang
// (scripts/fuzz.sh); the GoogleTest suite has the equivalent seeded random-stream property test.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "rteb/hal/nmea.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"
#include "rteb/hal/rtk_gps_localizer.hpp"

namespace {

using rteb::hal::NmeaParseResult;

void Check(const NmeaParseResult& r) {
  if (r.ok() != r.sentence.has_value()) __builtin_trap();
  if (!r.ok()) {
    if (r.message.empty()) __builtin_trap();
    return;
  }
  const std::string again = rteb::hal::EncodeNmeaSentence(*r.sentence);
  const NmeaParseResult reparsed = rteb::hal::ParseNmeaSentence(again);
  if (!reparsed.ok()) __builtin_trap();
  if (reparsed.sentence->message.index() != r.sentence->message.index()) __builtin_trap();
  if (reparsed.sentence->talker != r.sentence->talker) __builtin_trap();
}

rteb::hal::RtkGpsLocalizer MakeLocalizer() {
  rteb::hal::RtkGpsLocalizer::Options options;
  options.min_fix_quality = rteb::hal::GnssFixQuality::kGps;
  options.antenna_in_base_m = Eigen::Vector2d(0.5, 0.1);
  return rteb::hal::RtkGpsLocalizer(rteb::hal::GeodeticPoint{48.1173, 11.5167, 600.0}, options);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Check(rteb::hal::ParseNmeaSentence(text));

  rteb::hal::NmeaStreamReader reader;
  rteb::hal::RtkGpsLocalizer localizer = MakeLocalizer();
  const std::size_t chunk = size > 0 ? 1 + data[0] % 23 : 1;
  double t = 0.0;
  for (std::size_t pos = 0; pos < size; pos += chunk) {
    const std::size_t n = pos + chunk <= size ? chunk : size - pos;
    for (const NmeaParseResult& r : reader.Feed(data + pos, n)) {
      Check(r);
      (void)localizer.AddParseResult(r, t);
      const rteb::hal::LocalizedPose pose = localizer.GetPose(t);
      if (pose.ok() && !(pose.pose_in_map.IsFinite() && pose.covariance.allFinite())) __builtin_trap();
      if (!pose.ok() && pose.message.empty()) __builtin_trap();
      t += 0.05;
    }
  }
  for (const NmeaParseResult& r : reader.Flush()) Check(r);
  if (reader.statistics().bytes_received != size) __builtin_trap();
  return 0;
}
