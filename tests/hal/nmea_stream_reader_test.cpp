#include "rteb/hal/nmea_stream_reader.hpp"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rteb::hal {
namespace {

const std::string kGga = "$GNGGA,092725.00,5109.0262317,N,11401.8407304,W,4,12,0.80,1097.3600,M,-17.000,M,1.0,0000*5C\r\n";
const std::string kRmc = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n";
const std::string kHdt = "$GPHDT,274.07,T*03\r\n";
const std::string kGst = "$GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031*6A\r\n";

std::vector<NmeaStatus> Statuses(const std::vector<NmeaParseResult>& results) {
  std::vector<NmeaStatus> out;
  for (const auto& r : results) out.push_back(r.status);
  return out;
}

TEST(NmeaStreamReader, YieldsSentencesSplitAtEveryPossibleByte) {
  const std::string stream = kGga + kRmc + kHdt + kGst;
  for (std::size_t split = 0; split <= stream.size(); ++split) {
    NmeaStreamReader reader;
    auto results = reader.Feed(std::string_view(stream).substr(0, split));
    const auto rest = reader.Feed(std::string_view(stream).substr(split));
    results.insert(results.end(), rest.begin(), rest.end());
    ASSERT_EQ(results.size(), 4u) << "split at " << split;
    for (const auto& r : results) EXPECT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(std::holds_alternative<GgaSentence>(results[0].sentence->message));
    EXPECT_TRUE(std::holds_alternative<RmcSentence>(results[1].sentence->message));
    EXPECT_TRUE(std::holds_alternative<HdtSentence>(results[2].sentence->message));
    EXPECT_TRUE(std::holds_alternative<GstSentence>(results[3].sentence->message));
    EXPECT_EQ(reader.statistics().sentences_ok, 4u);
    EXPECT_EQ(reader.statistics().bytes_discarded, 0u);
    EXPECT_EQ(reader.statistics().bytes_received, stream.size());
  }
}

TEST(NmeaStreamReader, ByteByByteWithLfOnlyAndCrOnlyTerminators) {
  const std::string stream = "$GPHDT,274.07,T*03\n$GPHDT,274.07,T*03\r$GPHDT,274.07,T*03\r\n\r\n";
  NmeaStreamReader reader;
  std::size_t ok = 0;
  for (const char c : stream) {
    for (const auto& r : reader.Feed(std::string_view(&c, 1))) ok += r.ok() ? 1 : 0;
  }
  EXPECT_EQ(ok, 3u);
  EXPECT_EQ(reader.statistics().sentences_failed, 0u);
}

TEST(NmeaStreamReader, SkipsBinaryGarbageBetweenSentences) {
  // UBX-like binary frame and noise between two sentences.
  const std::string garbage("\xB5\x62\x01\x07\x00\x5C\xFF\x00junk", 13);
  NmeaStreamReader reader;
  const auto results = reader.Feed(garbage + kHdt + garbage + kHdt);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_TRUE(results[0].ok());
  EXPECT_TRUE(results[1].ok());
  EXPECT_EQ(reader.statistics().bytes_discarded, 2 * garbage.size());
}

TEST(NmeaStreamReader, ReportsTruncatedSentenceWhenANewOneStarts) {
  NmeaStreamReader reader;
  const auto results = reader.Feed("$GPGGA,123519,4807.0" + kHdt);
  EXPECT_EQ(Statuses(results), (std::vector<NmeaStatus>{NmeaStatus::kTruncated, NmeaStatus::kOk}));
  EXPECT_EQ(reader.statistics().sentences_failed, 1u);
}

TEST(NmeaStreamReader, ReportsOverlongLineOnceAndRecovers) {
  NmeaParseOptions options;
  options.max_sentence_length = 82;
  NmeaStreamReader reader(options);
  const std::string endless = "$GPGGA," + std::string(5000, '1');
  const auto results = reader.Feed(endless + "\r\n" + kHdt);
  EXPECT_EQ(Statuses(results), (std::vector<NmeaStatus>{NmeaStatus::kTooLong, NmeaStatus::kOk}));
  EXPECT_EQ(reader.statistics().bytes_discarded, endless.size());
}

TEST(NmeaStreamReader, ReportsErrorsInStreamOrder) {
  NmeaStreamReader reader;
  const auto results = reader.Feed(kHdt + "$GPHDT,274.07,T*04\r\n" + "$GPGSV,1,1,00*79\r\n" + kRmc);
  EXPECT_EQ(Statuses(results), (std::vector<NmeaStatus>{NmeaStatus::kOk, NmeaStatus::kChecksumMismatch,
                                                        NmeaStatus::kUnsupportedSentence, NmeaStatus::kOk}));
}

TEST(NmeaStreamReader, FlushReportsUnfinishedSentenceAndResetClears) {
  NmeaStreamReader reader;
  EXPECT_TRUE(reader.Feed("$GPHDT,274.07,T*03").empty());
  const auto flushed = reader.Flush();
  ASSERT_EQ(flushed.size(), 1u);
  EXPECT_EQ(flushed[0].status, NmeaStatus::kTruncated);
  EXPECT_TRUE(reader.Flush().empty());
  reader.Feed("$GPHDT,2");
  reader.Reset();
  EXPECT_EQ(reader.statistics().bytes_received, 0u);
  const auto after = reader.Feed("74.07,T*03\r\n" + kHdt);
  ASSERT_EQ(after.size(), 1u);  // the fragment before Reset is forgotten
  EXPECT_TRUE(after[0].ok());
  EXPECT_TRUE(reader.Feed(nullptr, 0).empty());
}

TEST(NmeaStreamReader, InvalidOptionsThrowAtConstruction) {
  NmeaParseOptions bad;
  bad.max_sentence_length = 0;
  EXPECT_THROW(NmeaStreamReader{bad}, std::invalid_argument);
}

/// Property: random byte streams (uniform bytes, and valid sentences with random corruption,
/// fed in random chunk sizes) never crash, every result is either ok with a sentence or an error
/// with a message, and the counters add up.
TEST(NmeaStreamReader, RandomByteStreamsNeverCrashAndCountersAddUp) {
  std::mt19937_64 rng(2024);
  const std::string valid = kGga + kRmc + kHdt + kGst;
  const std::string alphabet = "$*,.\r\n0123456789ABCDEFGNPSTVWMK-";
  for (int trial = 0; trial < 300; ++trial) {
    std::string stream;
    const int kind = trial % 3;
    const std::size_t length = std::uniform_int_distribution<std::size_t>(0, 3000)(rng);
    for (std::size_t i = 0; i < length; ++i) {
      if (kind == 0) {
        stream.push_back(static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng)));
      } else if (kind == 1) {
        stream.push_back(alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)]);
      } else {
        char c = valid[i % valid.size()];
        if (std::uniform_int_distribution<int>(0, 40)(rng) == 0) c ^= static_cast<char>(1 << (rng() % 8));
        stream.push_back(c);
      }
    }
    NmeaStreamReader reader;
    std::size_t ok = 0, failed = 0;
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t chunk = std::uniform_int_distribution<std::size_t>(1, 64)(rng);
      for (const auto& r : reader.Feed(std::string_view(stream).substr(pos, chunk))) {
        if (r.ok()) {
          ASSERT_TRUE(r.sentence.has_value());
          ++ok;
        } else {
          ASSERT_FALSE(r.sentence.has_value());
          ASSERT_FALSE(r.message.empty()) << ToString(r.status);
          ++failed;
        }
      }
      pos += chunk;
    }
    for (const auto& r : reader.Flush()) failed += r.ok() ? 0 : 1;
    EXPECT_EQ(reader.statistics().sentences_ok, ok);
    EXPECT_EQ(reader.statistics().sentences_failed, failed);
    EXPECT_EQ(reader.statistics().bytes_received, stream.size());
    EXPECT_LE(reader.statistics().bytes_discarded, stream.size());
    if (kind == 2 && length > 2 * valid.size()) {
      EXPECT_GT(ok, 0u) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace rteb::hal
