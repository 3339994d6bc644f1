#include "rteb/hal/nmea.hpp"

#include <clocale>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace rteb::hal {
namespace {

/// "$" + body + "*hh": the checksum computed here independently of the parser (XOR of the body),
/// so that field errors can be tested with otherwise valid sentences.
std::string Framed(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum ^= static_cast<unsigned char>(c);
  const char* hex = "0123456789ABCDEF";
  return "$" + body + "*" + hex[sum >> 4] + hex[sum & 15];
}

NmeaStatus StatusOf(const std::string& line) { return ParseNmeaSentence(line).status; }

template <typename T>
T Parse(const std::string& line, std::string* talker = nullptr) {
  const NmeaParseResult r = ParseNmeaSentence(line);
  EXPECT_TRUE(r.ok()) << line << ": " << ToString(r.status) << " " << r.message;
  if (!r.ok()) return T();
  EXPECT_TRUE(std::holds_alternative<T>(r.sentence->message));
  if (talker) *talker = r.sentence->talker;
  return std::get<T>(r.sentence->message);
}

// --- Published example sentences (their checksums are the published ones) -----------------------

TEST(Nmea, ChecksumOfPublishedExamples) {
  EXPECT_EQ(NmeaChecksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0x47);
  EXPECT_EQ(NmeaChecksum("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K"), 0x48);
  EXPECT_EQ(NmeaChecksum(""), 0);
}

TEST(Nmea, ParsesClassicGga) {
  std::string talker;
  const auto gga = Parse<GgaSentence>("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n", &talker);
  EXPECT_EQ(talker, "GP");
  ASSERT_TRUE(gga.utc_time_s);
  EXPECT_DOUBLE_EQ(*gga.utc_time_s, 12 * 3600 + 35 * 60 + 19);
  ASSERT_TRUE(gga.latitude_deg && gga.longitude_deg);
  EXPECT_NEAR(*gga.latitude_deg, 48.0 + 7.038 / 60.0, 1e-12);
  EXPECT_NEAR(*gga.longitude_deg, 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_EQ(gga.fix_quality, GnssFixQuality::kGps);
  EXPECT_EQ(gga.satellites_used, 8);
  EXPECT_DOUBLE_EQ(*gga.hdop, 0.9);
  EXPECT_DOUBLE_EQ(*gga.altitude_msl_m, 545.4);
  EXPECT_DOUBLE_EQ(*gga.geoid_separation_m, 46.9);
  EXPECT_FALSE(gga.age_of_corrections_s);
  EXPECT_FALSE(gga.reference_station_id);
}

TEST(Nmea, ParsesRtkFixedGgaWithHighPrecisionAndWesternLongitude) {
  std::string talker;
  const auto gga = Parse<GgaSentence>(
      "$GNGGA,092725.00,5109.0262317,N,11401.8407304,W,4,12,0.80,1097.3600,M,-17.000,M,1.0,0000*5C", &talker);
  EXPECT_EQ(talker, "GN");
  EXPECT_EQ(gga.fix_quality, GnssFixQuality::kRtkFixed);
  EXPECT_NEAR(*gga.utc_time_s, 9 * 3600 + 27 * 60 + 25.0, 1e-9);
  EXPECT_NEAR(*gga.latitude_deg, 51.0 + 9.0262317 / 60.0, 1e-12);
  EXPECT_NEAR(*gga.longitude_deg, -(114.0 + 1.8407304 / 60.0), 1e-12);
  EXPECT_DOUBLE_EQ(*gga.geoid_separation_m, -17.0);
  EXPECT_DOUBLE_EQ(*gga.age_of_corrections_s, 1.0);
  EXPECT_EQ(gga.reference_station_id, 0);
}

TEST(Nmea, ParsesRtkFloatGgaWithEightDecimalMinutes) {
  const auto gga = Parse<GgaSentence>(
      "$GPGGA,172814.0,3723.46587704,N,12202.26957864,W,5,6,1.2,18.893,M,-25.669,M,2.0,0031*48");
  EXPECT_EQ(gga.fix_quality, GnssFixQuality::kRtkFloat);
  EXPECT_NEAR(*gga.latitude_deg, 37.0 + 23.46587704 / 60.0, 1e-12);
  EXPECT_NEAR(*gga.longitude_deg, -(122.0 + 2.26957864 / 60.0), 1e-12);
  EXPECT_EQ(gga.satellites_used, 6);
  EXPECT_EQ(gga.reference_station_id, 31);
}

TEST(Nmea, ParsesGgaWithoutFixAndEmptyPosition) {
  const auto gga = Parse<GgaSentence>("$GLGGA,000000.00,,,,,0,00,99.99,,,,,,*7A");
  EXPECT_EQ(gga.fix_quality, GnssFixQuality::kInvalid);
  EXPECT_FALSE(gga.latitude_deg);
  EXPECT_FALSE(gga.longitude_deg);
  EXPECT_FALSE(gga.altitude_msl_m);
}

TEST(Nmea, ParsesRmc) {
  const auto rmc = Parse<RmcSentence>("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A");
  EXPECT_TRUE(rmc.status_valid);
  EXPECT_TRUE(rmc.IsValid());
  EXPECT_NEAR(*rmc.speed_over_ground_mps, 22.4 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(*rmc.course_over_ground_deg, 84.4);
  ASSERT_TRUE(rmc.date);
  EXPECT_EQ(rmc.date->day, 23);
  EXPECT_EQ(rmc.date->month, 3);
  EXPECT_EQ(rmc.date->year, 1994);
  EXPECT_DOUBLE_EQ(*rmc.magnetic_variation_deg, -3.1);
  EXPECT_FALSE(rmc.mode);
}

TEST(Nmea, ParsesRmcWithRtkModeIndicator) {
  const auto rmc = Parse<RmcSentence>("$GNRMC,092725.00,A,5109.0262317,N,11401.8407304,W,0.004,77.52,091202,,,R*46");
  EXPECT_EQ(rmc.mode, 'R');
  EXPECT_EQ(rmc.date->year, 2002);
  EXPECT_FALSE(rmc.magnetic_variation_deg);
  const auto not_valid = Parse<RmcSentence>(Framed("GNRMC,092725.00,A,,,,,,,091202,,,N"));
  EXPECT_FALSE(not_valid.IsValid());
  EXPECT_FALSE(not_valid.latitude_deg);
  const auto warning = Parse<RmcSentence>(Framed("GPRMC,092725.00,V,,,,,,,091202,,"));
  EXPECT_FALSE(warning.status_valid);
}

TEST(Nmea, ParsesVtg) {
  const auto vtg = Parse<VtgSentence>("$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48");
  EXPECT_DOUBLE_EQ(*vtg.course_true_deg, 54.7);
  EXPECT_DOUBLE_EQ(*vtg.course_magnetic_deg, 34.4);
  EXPECT_NEAR(*vtg.speed_over_ground_mps, 5.5 * 1852.0 / 3600.0, 1e-12);
  EXPECT_TRUE(vtg.IsValid());
  const auto stopped = Parse<VtgSentence>("$GPVTG,,T,,M,0.00,N,0.00,K,N*2C");
  EXPECT_FALSE(stopped.course_true_deg);
  EXPECT_EQ(stopped.mode, 'N');
  EXPECT_FALSE(stopped.IsValid());
  // Speed from the km/h field when the knots field is empty.
  const auto kph = Parse<VtgSentence>(Framed("GPVTG,10.0,T,,M,,N,3.6,K,A"));
  EXPECT_NEAR(*kph.speed_over_ground_mps, 1.0, 1e-12);
}

TEST(Nmea, ParsesGst) {
  const auto gst = Parse<GstSentence>("$GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031*6A");
  EXPECT_DOUBLE_EQ(*gst.rms_residual, 0.006);
  EXPECT_DOUBLE_EQ(*gst.semi_major_stddev_m, 0.023);
  EXPECT_DOUBLE_EQ(*gst.semi_minor_stddev_m, 0.020);
  EXPECT_DOUBLE_EQ(*gst.semi_major_orientation_deg, 273.6);
  EXPECT_DOUBLE_EQ(*gst.latitude_stddev_m, 0.023);
  EXPECT_DOUBLE_EQ(*gst.longitude_stddev_m, 0.020);
  EXPECT_DOUBLE_EQ(*gst.altitude_stddev_m, 0.031);
  std::string talker;
  Parse<GstSentence>("$GAGST,092725.00,0.011,0.015,0.010,35.0,0.014,0.012,0.025*7F", &talker);
  EXPECT_EQ(talker, "GA");
}

TEST(Nmea, ParsesHdtWithAnyTalker) {
  std::string talker;
  const auto hdt = Parse<HdtSentence>("$GPHDT,274.07,T*03", &talker);
  EXPECT_DOUBLE_EQ(*hdt.heading_true_deg, 274.07);
  const auto none = Parse<HdtSentence>("$HEHDT,,T*01", &talker);
  EXPECT_EQ(talker, "HE");
  EXPECT_FALSE(none.heading_true_deg);
}

TEST(Nmea, LowerCaseChecksumAndMissingChecksumWhenAllowed) {
  EXPECT_TRUE(ParseNmeaSentence("$GPHDT,274.07,T*03").ok());
  EXPECT_TRUE(ParseNmeaSentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47").ok());
  // 0x4A written as "4a".
  EXPECT_TRUE(ParseNmeaSentence("$GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031*6a").ok());
  NmeaParseOptions lax;
  lax.require_checksum = false;
  EXPECT_TRUE(ParseNmeaSentence("$GPHDT,274.07,T", lax).ok());
  EXPECT_EQ(ParseNmeaSentence("$GPHDT,274.07,T").status, NmeaStatus::kMissingChecksum);
}

TEST(Nmea, OptionsValidity) {
  std::string why;
  EXPECT_TRUE(NmeaParseOptions().IsValid(&why)) << why;
  NmeaParseOptions bad;
  bad.max_sentence_length = 3;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("max_sentence_length"), std::string::npos);
}

// --- Every error case --------------------------------------------------------------------------

TEST(NmeaErrors, FramingErrors) {
  EXPECT_EQ(StatusOf(""), NmeaStatus::kEmpty);
  EXPECT_EQ(StatusOf("\r\n"), NmeaStatus::kEmpty);
  EXPECT_EQ(StatusOf("GPHDT,274.07,T*03"), NmeaStatus::kMissingStart);
  EXPECT_EQ(StatusOf("!AIVDM,1,1,,A,13aEOK?P00PD2wVMdLDRhgvL289?,0*26"), NmeaStatus::kMissingStart);
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T*3"), NmeaStatus::kMalformedChecksum);
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T*033"), NmeaStatus::kMalformedChecksum);
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T*G3"), NmeaStatus::kMalformedChecksum);
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T*"), NmeaStatus::kMalformedChecksum);
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T*04"), NmeaStatus::kChecksumMismatch);
  EXPECT_EQ(StatusOf("$GPHDT,274.08,T*03"), NmeaStatus::kChecksumMismatch);  // one corrupted digit
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T"), NmeaStatus::kMissingChecksum);
  EXPECT_EQ(StatusOf("$GPHDT,27*4.07,T*03"), NmeaStatus::kInvalidCharacter);
  EXPECT_EQ(StatusOf("$GPHDT,27$4.07,T*03"), NmeaStatus::kInvalidCharacter);
  EXPECT_EQ(StatusOf(std::string("$GPHDT,27\x01" "4.07,T*03")), NmeaStatus::kInvalidCharacter);
  EXPECT_EQ(StatusOf(std::string("$GPHDT,27\xC3\xA9,T*03")), NmeaStatus::kInvalidCharacter);
  EXPECT_EQ(StatusOf(std::string("$GPHDT,2\0" "74.07,T*03", 18)), NmeaStatus::kInvalidCharacter);
  EXPECT_EQ(StatusOf("$GPHDT,274.07,T*03\r\n$GPHDT"), NmeaStatus::kInvalidCharacter);
  EXPECT_EQ(StatusOf("$" + std::string(200, 'A')), NmeaStatus::kTooLong);
  const std::string message = ParseNmeaSentence("$GPHDT,274.07,T*04").message;
  EXPECT_NE(message.find("*04"), std::string::npos) << message;
  EXPECT_NE(message.find("*03"), std::string::npos) << message;
}

TEST(NmeaErrors, AddressErrors) {
  EXPECT_EQ(StatusOf(Framed("")), NmeaStatus::kBadAddress);
  EXPECT_EQ(StatusOf(Framed("GPHD,274.07,T")), NmeaStatus::kBadAddress);
  EXPECT_EQ(StatusOf(Framed("gphdt,274.07,T")), NmeaStatus::kBadAddress);
  EXPECT_EQ(StatusOf(Framed("G1HDT,274.07,T")), NmeaStatus::kBadAddress);
  EXPECT_EQ(StatusOf(Framed("GPHDTX,274.07,T")), NmeaStatus::kBadAddress);
  EXPECT_EQ(StatusOf("$GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00*74"),
            NmeaStatus::kUnsupportedSentence);
  EXPECT_EQ(StatusOf(Framed("PUBX,00,081350.00,4717.113210,N")), NmeaStatus::kUnsupportedSentence);
}

TEST(NmeaErrors, WrongFieldCounts) {
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,")),
            NmeaStatus::kWrongFieldCount);
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,,")),
            NmeaStatus::kWrongFieldCount);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1")),
            NmeaStatus::kWrongFieldCount);
  EXPECT_EQ(StatusOf(Framed("GPVTG,054.7,T,034.4,M,005.5,N,010.2")), NmeaStatus::kWrongFieldCount);
  EXPECT_EQ(StatusOf(Framed("GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020")), NmeaStatus::kWrongFieldCount);
  EXPECT_EQ(StatusOf(Framed("GPHDT,274.07")), NmeaStatus::kWrongFieldCount);
  EXPECT_EQ(StatusOf(Framed("GPHDT")), NmeaStatus::kWrongFieldCount);
}

TEST(NmeaErrors, EmptyRequiredFields) {
  // Fix quality empty.
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,,08,0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kMissingField);
  // A fix but no position.
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,,,,,4,08,0.9,545.4,M,46.9,M,,")), NmeaStatus::kMissingField);
  // Latitude without hemisphere, hemisphere without latitude.
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kMissingField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")), NmeaStatus::kMissingField);
  // Latitude without longitude.
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,,,0,08,0.9,545.4,M,46.9,M,,")), NmeaStatus::kMissingField);
  // Altitude without its unit.
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,,46.9,M,,")),
            NmeaStatus::kMissingField);
  // RMC status, HDT reference, magnetic variation direction.
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W")),
            NmeaStatus::kMissingField);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,")),
            NmeaStatus::kMissingField);
  EXPECT_EQ(StatusOf(Framed("GPHDT,274.07,")), NmeaStatus::kMissingField);
  EXPECT_EQ(StatusOf(Framed("GPVTG,054.7,,034.4,M,005.5,N,010.2,K")), NmeaStatus::kMissingField);
}

TEST(NmeaErrors, NonNumericAndMalformedFields) {
  const std::string gga_tail = ",N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
  for (const char* lat : {"48O7.038", "4807,038", "-4807.038", "+4807.038", "4807.0.38", "4807.03e1", "nan",
                          "inf", "7", ".5", "480700.038", "0x12"}) {
    const std::string line = Framed(std::string("GPGGA,123519,") + lat + gga_tail);
    // "4807,038" splits into two fields: a wrong field count; the rest are bad fields.
    const NmeaStatus s = StatusOf(line);
    EXPECT_TRUE(s == NmeaStatus::kBadField || s == NmeaStatus::kWrongFieldCount) << lat << " " << ToString(s);
  }
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,12a519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,12351,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")), NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,one,08,0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,1,8.5,0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,F,46.9,M,,")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPGGA,123519,4807.038,N,01131.000,E,1,08, 0.9,545.4,M,46.9,M,,")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,X,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,2303945,003.1,W")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W,Q")),
            NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPHDT,1e2,T")), NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPHDT,274.07,M")), NmeaStatus::kBadField);
  EXPECT_EQ(StatusOf(Framed("GPHDT,-,T")), NmeaStatus::kBadField);
  const std::string message = ParseNmeaSentence(Framed("GPHDT,abc,T")).message;
  EXPECT_NE(message.find("HDT field 1 (heading)"), std::string::npos) << message;
}

TEST(NmeaErrors, OutOfRangeValues) {
  const auto gga = [](const std::string& fields) { return StatusOf(Framed("GPGGA," + fields)); };
  EXPECT_EQ(gga("123519,9100.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,9000.001,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,18100.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,01131.000,E,1,100,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,01131.000,E,1,08,-0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,-1.0,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,1.0,1024"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123519,4807.038,N,01131.000,E,1,08,0.9,99999999,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("243519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("126019,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gga("123561,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,-22.4,084.4,230394,003.1,W")),
            NmeaStatus::kOutOfRange);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,361.0,230394,003.1,W")),
            NmeaStatus::kOutOfRange);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,320394,003.1,W")),
            NmeaStatus::kOutOfRange);
  EXPECT_EQ(StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,231394,003.1,W")),
            NmeaStatus::kOutOfRange);
  EXPECT_EQ(StatusOf(Framed("GPGST,172814.0,0.006,-0.023,0.020,273.6,0.023,0.020,0.031")), NmeaStatus::kOutOfRange);
  EXPECT_EQ(StatusOf(Framed("GPHDT,360.5,T")), NmeaStatus::kOutOfRange);
  const std::string huge = Framed("GPHDT," + std::string(80, '9') + ",T");
  EXPECT_EQ(StatusOf(huge), NmeaStatus::kOutOfRange);
}

TEST(NmeaErrors, LeapSecondsOnlyAtTheEndOfTheDayAndOnlyRealDates) {
  const auto gst = [](const std::string& time) {
    return StatusOf(Framed("GPGST," + time + ",0.006,0.023,0.020,273.6,0.023,0.020,0.031"));
  };
  EXPECT_EQ(gst("120060"), NmeaStatus::kOutOfRange);  // would read as 12:01:00
  EXPECT_EQ(gst("000060.5"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gst("235960.50"), NmeaStatus::kOk);  // the leap second
  EXPECT_EQ(gst("235961"), NmeaStatus::kOutOfRange);
  EXPECT_EQ(gst("235959.99"), NmeaStatus::kOk);
  const auto rmc_date = [](const std::string& date) {
    return StatusOf(Framed("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4," + date + ",003.1,W"));
  };
  EXPECT_EQ(rmc_date("300224"), NmeaStatus::kOutOfRange);  // 30 February
  EXPECT_EQ(rmc_date("310424"), NmeaStatus::kOutOfRange);  // 31 April
  EXPECT_EQ(rmc_date("290223"), NmeaStatus::kOutOfRange);  // 2023 is no leap year
  EXPECT_EQ(rmc_date("290224"), NmeaStatus::kOk);
  EXPECT_EQ(rmc_date("290200"), NmeaStatus::kOk);  // 2000 is one (divisible by 400)
  EXPECT_EQ(rmc_date("311224"), NmeaStatus::kOk);
}

TEST(NmeaErrors, CoordinatesNeedEveryDegreeDigit) {
  const auto gga = [](const std::string& lat, const std::string& lon) {
    return StatusOf(Framed("GPGGA,123519," + lat + ",N," + lon + ",E,1,08,0.9,545.4,M,46.9,M,,"));
  };
  // A dropped digit would otherwise read as a different place (807.038 as 8 deg 07').
  EXPECT_EQ(gga("807.038", "01131.000"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("48", "01131.000"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("07.038", "01131.000"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("4807.038", "1131.000"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("4807.038", "31.000"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("48070.38", "01131.000"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("4807.038", "011310.00"), NmeaStatus::kBadField);
  EXPECT_EQ(gga("4807", "01131"), NmeaStatus::kOk);  // no fraction is fine
}

TEST(Nmea, EncodedTimesStayOnTheirDay) {
  const auto encoded_time = [](double utc_s) {
    RmcSentence rmc;
    rmc.utc_time_s = utc_s;
    rmc.status_valid = true;
    rmc.latitude_deg = 48.1173;
    rmc.longitude_deg = 11.5167;
    rmc.speed_over_ground_mps = 0.0;
    rmc.date = NmeaDate{29, 2, 2024};
    const std::string line = EncodeNmeaSentence(NmeaSentence{"GP", rmc});
    const auto back = Parse<RmcSentence>(line);
    EXPECT_EQ(back.date->day, 29);
    return line.substr(7, 9);
  };
  EXPECT_EQ(encoded_time(86399.996), "235959.99");  // not 00:00 of the same date
  EXPECT_EQ(encoded_time(86399.999999), "235959.99");
  EXPECT_EQ(encoded_time(86400.5), "235960.50");  // a leap second is written as one
  EXPECT_EQ(encoded_time(86400.999), "235960.99");
  EXPECT_EQ(encoded_time(0.004), "000000.00");
  EXPECT_EQ(encoded_time(45296.78), "123456.78");
  EXPECT_EQ(encoded_time(86401.25), "000001.25");  // outside a day: wrapped
  EXPECT_EQ(encoded_time(-1.0), "235959.00");
  // The leap second reads back as itself.
  RmcSentence leap;
  leap.utc_time_s = 86400.5;
  EXPECT_NEAR(*Parse<RmcSentence>(EncodeNmeaSentence(NmeaSentence{"GP", leap})).utc_time_s, 86400.5, 1e-9);
}

TEST(Nmea, IndependentOfTheCLocale) {
  // A locale with a decimal comma must not change parsing (std::from_chars ignores it). Not every
  // machine has such a locale installed; the assertion holds either way.
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  const bool switched = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr;
  const auto hdt = Parse<HdtSentence>("$GPHDT,274.07,T*03");
  EXPECT_DOUBLE_EQ(*hdt.heading_true_deg, 274.07);
  std::setlocale(LC_NUMERIC, saved.c_str());
  if (!switched) GTEST_LOG_(INFO) << "de_DE.UTF-8 not installed; parsed in the C locale";
}

// --- Encoding round trip ---------------------------------------------------------------------

TEST(Nmea, EncodeThenParseReproducesEverySentenceType) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lat(-89.9, 89.9), lon(-179.9, 179.9), unit(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    GgaSentence gga;
    gga.utc_time_s = 86399.0 * unit(rng);
    gga.latitude_deg = lat(rng);
    gga.longitude_deg = lon(rng);
    gga.fix_quality = GnssFixQuality::kRtkFixed;
    gga.satellites_used = 17;
    gga.hdop = 0.61;
    gga.altitude_msl_m = 1000.0 * unit(rng) - 100.0;
    gga.geoid_separation_m = 47.123;
    gga.age_of_corrections_s = 1.2;
    gga.reference_station_id = 1023;
    const std::string line = EncodeNmeaSentence(NmeaSentence{"GN", gga});
    ASSERT_EQ(line.substr(line.size() - 2), "\r\n");
    const auto back = Parse<GgaSentence>(line);
    // 1e-7 arc-minutes is 1.7e-9 degrees.
    EXPECT_NEAR(*back.latitude_deg, *gga.latitude_deg, 1e-9);
    EXPECT_NEAR(*back.longitude_deg, *gga.longitude_deg, 1e-9);
    EXPECT_NEAR(*back.utc_time_s, *gga.utc_time_s, 0.005 + 1e-9);
    EXPECT_NEAR(*back.altitude_msl_m, *gga.altitude_msl_m, 0.0005 + 1e-12);
    EXPECT_EQ(back.fix_quality, gga.fix_quality);
    EXPECT_EQ(back.reference_station_id, 1023);
  }
  RmcSentence rmc;
  rmc.utc_time_s = 3600.5;
  rmc.status_valid = true;
  rmc.latitude_deg = -33.8568;
  rmc.longitude_deg = 151.2153;
  rmc.speed_over_ground_mps = 1.234;
  rmc.course_over_ground_deg = 359.9994;
  rmc.date = NmeaDate{29, 2, 2024};
  rmc.magnetic_variation_deg = -12.5;
  rmc.mode = 'F';
  const auto rmc_back = Parse<RmcSentence>(EncodeNmeaSentence(NmeaSentence{"GP", rmc}));
  EXPECT_NEAR(*rmc_back.latitude_deg, -33.8568, 1e-9);
  EXPECT_NEAR(*rmc_back.speed_over_ground_mps, 1.234, 3e-4);
  EXPECT_NEAR(*rmc_back.course_over_ground_deg, 359.9994, 1e-3);
  EXPECT_EQ(rmc_back.date->day, 29);
  EXPECT_EQ(rmc_back.date->year, 2024);
  EXPECT_DOUBLE_EQ(*rmc_back.magnetic_variation_deg, -12.5);
  EXPECT_EQ(rmc_back.mode, 'F');

  VtgSentence vtg;
  vtg.course_true_deg = 12.25;
  vtg.speed_over_ground_mps = 0.5;
  vtg.mode = 'R';
  const auto vtg_back = Parse<VtgSentence>(EncodeNmeaSentence(NmeaSentence{"GN", vtg}));
  EXPECT_NEAR(*vtg_back.course_true_deg, 12.25, 1e-9);
  EXPECT_NEAR(*vtg_back.speed_over_ground_mps, 0.5, 3e-4);

  GstSentence gst;
  gst.utc_time_s = 0.0;
  gst.semi_major_stddev_m = 0.012;
  gst.semi_minor_stddev_m = 0.008;
  gst.semi_major_orientation_deg = 45.0;
  gst.latitude_stddev_m = 0.01;
  gst.longitude_stddev_m = 0.011;
  const auto gst_back = Parse<GstSentence>(EncodeNmeaSentence(NmeaSentence{"GN", gst}));
  EXPECT_DOUBLE_EQ(*gst_back.semi_minor_stddev_m, 0.008);
  EXPECT_FALSE(gst_back.rms_residual);
  EXPECT_FALSE(gst_back.altitude_stddev_m);

  HdtSentence hdt;
  hdt.heading_true_deg = 90.5;
  EXPECT_EQ(EncodeNmeaSentence(NmeaSentence{"GP", hdt}), "$GPHDT,90.500,T*09\r\n");
  EXPECT_EQ(EncodeNmeaSentence(NmeaSentence{"bad", HdtSentence{}}), "$GNHDT,,T*05\r\n");
}

}  // namespace
}  // namespace rteb::hal
