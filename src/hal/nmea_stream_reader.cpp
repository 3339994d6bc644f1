#include "rteb/hal/nmea_stream_reader.hpp"

#include <stdexcept>
#include <utility>

namespace rteb::hal {

NmeaStreamReader::NmeaStreamReader(const NmeaParseOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("NmeaStreamReader: " + why);
  buffer_.reserve(options_.max_sentence_length);
}

std::vector<NmeaParseResult> NmeaStreamReader::Feed(std::string_view bytes) {
  std::vector<NmeaParseResult> out;
  statistics_.bytes_received += bytes.size();
  for (const char c : bytes) Consume(c, &out);
  return out;
}

std::vector<NmeaParseResult> NmeaStreamReader::Feed(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size == 0) return {};
  return Feed(std::string_view(reinterpret_cast<const char*>(data), size));
}

std::vector<NmeaParseResult> NmeaStreamReader::Flush() {
  std::vector<NmeaParseResult> out;
  if (in_sentence_) {
    NmeaParseResult r;
    r.status = NmeaStatus::kTruncated;
    r.message = "stream ended inside a sentence (" + std::to_string(buffer_.size()) + " characters)";
    Emit(std::move(r), &out);
  }
  in_sentence_ = false;
  buffer_.clear();
  return out;
}

void NmeaStreamReader::Reset() {
  statistics_ = Statistics();
  buffer_.clear();
  in_sentence_ = false;
}

void NmeaStreamReader::Emit(NmeaParseResult result, std::vector<NmeaParseResult>* out) {
  if (result.ok()) {
    ++statistics_.sentences_ok;
  } else {
    ++statistics_.sentences_failed;
  }
  out->push_back(std::move(result));
}

void NmeaStreamReader::Consume(char c, std::vector<NmeaParseResult>* out) {
  if (c == '$') {
    if (in_sentence_) {
      NmeaParseResult r;
      r.status = NmeaStatus::kTruncated;
      r.message = "a new '$' arrived after " + std::to_string(buffer_.size()) +
                  " characters, before the line ended: sentence cut short";
      Emit(std::move(r), out);
    }
    buffer_.assign(1, c);
    in_sentence_ = true;
    return;
  }
  if (c == '\r' || c == '\n') {
    if (in_sentence_) {
      Emit(ParseNmeaSentence(buffer_, options_), out);
      buffer_.clear();
      in_sentence_ = false;
    }
    return;
  }
  if (!in_sentence_) {
    ++statistics_.bytes_discarded;
    return;
  }
  if (buffer_.size() >= options_.max_sentence_length) {
    NmeaParseResult r;
    r.status = NmeaStatus::kTooLong;
    r.message = "no line end within " + std::to_string(options_.max_sentence_length) +
                " characters; skipping to the next sentence";
    Emit(std::move(r), out);
    statistics_.bytes_discarded += buffer_.size() + 1;
    buffer_.clear();
    in_sentence_ = false;
    return;
  }
  buffer_.push_back(c);
}

}  // namespace rteb::hal
