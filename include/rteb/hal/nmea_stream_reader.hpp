#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rteb/hal/export.hpp"
#include "rteb/hal/nmea.hpp"

namespace rteb::hal {

/// Cuts a byte stream from a serial port (or a log file, or a TCP socket) into NMEA sentences
/// and parses them. Bytes may arrive in chunks of any size, split anywhere.
///
/// Framing: a sentence starts at '$' and ends at CR or LF. Bytes outside a sentence (binary
/// protocols interleaved on the same port, noise) are skipped and counted. A '$' inside a
/// sentence ends the unfinished one with `NmeaStatus::kTruncated` and starts a new one. A
/// sentence longer than `max_sentence_length` yields `kTooLong` once, and its remaining bytes
/// are skipped up to the next '$' or line end. Memory use is bounded by `max_sentence_length`.
///
/// Not thread-safe: one reader per port, fed from one thread.
class RTEB_HAL_EXPORT NmeaStreamReader {
 public:
  /// Counters since construction or `Reset()`.
  struct Statistics {
    /// Every byte given to `Feed`.
    std::size_t bytes_received = 0;
    /// Bytes outside any sentence and the bytes of over-long sentences (line terminators are
    /// not counted).
    std::size_t bytes_discarded = 0;
    /// Sentences that parsed.
    std::size_t sentences_ok = 0;
    /// Sentences that gave an error result (any status but kOk).
    std::size_t sentences_failed = 0;
  };

  /// Throws std::invalid_argument when `options` are invalid.
  explicit NmeaStreamReader(const NmeaParseOptions& options = {});

  /// Consumes `bytes` and returns, in stream order, one result for every sentence that ended
  /// inside them (successes and errors). An unfinished sentence is kept for the next call.
  std::vector<NmeaParseResult> Feed(std::string_view bytes);
  /// As above, for raw bytes; `data` may be null when `size` is 0.
  std::vector<NmeaParseResult> Feed(const std::uint8_t* data, std::size_t size);

  /// Ends the stream: an unfinished sentence is reported as kTruncated. The reader stays usable.
  std::vector<NmeaParseResult> Flush();

  /// Forgets any unfinished sentence and zeroes the statistics.
  void Reset();

  const Statistics& statistics() const { return statistics_; }
  const NmeaParseOptions& options() const { return options_; }

 private:
  void Consume(char c, std::vector<NmeaParseResult>* out);
  void Emit(NmeaParseResult result, std::vector<NmeaParseResult>* out);

  NmeaParseOptions options_;
  Statistics statistics_;
  std::string buffer_;
  bool in_sentence_ = false;
};

}  // namespace rteb::hal
