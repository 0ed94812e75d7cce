#include "components/gps/nmea_parser.hpp"

#include <gtest/gtest.h>

#include <string>

#include "components/gps/test/nmea_test_support.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::gps {
namespace {

using test::with_checksum;

constexpr const char* kTrimbleRtkGga =
    "$GNGGA,133859.80,4134.50180205,N,09345.03586649,W,4,19,0.7,280.827,M,-31.442,M,5.8,0002*6D";

Sentence parse_ok(std::string_view line) {
  Sentence sentence;
  const NmeaParseResult result = parse_nmea_sentence(line, sentence);
  EXPECT_EQ(result.status, NmeaStatus::kOk) << line << " -> " << describe(result.status) << " field "
                                            << static_cast<int>(result.field);
  return sentence;
}

NmeaParseResult parse(std::string_view line) {
  Sentence sentence;
  return parse_nmea_sentence(line, sentence);
}

TEST(NmeaParserTest, DecodesEveryGgaField) {
  const Sentence sentence = parse_ok(kTrimbleRtkGga);
  EXPECT_EQ(sentence.talker, Talker::kMultiGnss);
  ASSERT_EQ(sentence.type, SentenceType::kGga);
  const auto& gga = std::get<GgaData>(sentence.data);
  EXPECT_EQ(*gga.time, (UtcTime{13, 38, 59, 800'000'000}));
  EXPECT_NEAR(*gga.lat_deg, 41.0 + 34.50180205 / 60.0, 1e-13);
  EXPECT_NEAR(*gga.lon_deg, -(93.0 + 45.03586649 / 60.0), 1e-13);
  EXPECT_EQ(gga.fix_quality, FixQuality::kRtkFixed);
  EXPECT_EQ(*gga.satellites_used, 19);
  EXPECT_DOUBLE_EQ(*gga.hdop, 0.7);
  EXPECT_DOUBLE_EQ(*gga.alt_msl_m, 280.827);
  EXPECT_DOUBLE_EQ(*gga.geoid_separation_m, -31.442);
  EXPECT_DOUBLE_EQ(*gga.dgps_age_s, 5.8);
  EXPECT_EQ(*gga.dgps_station_id, 2);
}

TEST(NmeaParserTest, KeepsTheTenthOfAMicrodegreeOfHighPrecisionCoordinates) {
  // Two fixes 1e-8 minutes apart (about 0.02 mm) must stay distinct and exactly spaced.
  const auto a = std::get<GgaData>(parse_ok(with_checksum("GNGGA,000000,4134.49795459,N,09345.03431408,W,4,12,0.7,1.0,M,0.0,M,,")).data);
  const auto b = std::get<GgaData>(parse_ok(with_checksum("GNGGA,000000,4134.49795460,N,09345.03431408,W,4,12,0.7,1.0,M,0.0,M,,")).data);
  EXPECT_NEAR(*b.lat_deg - *a.lat_deg, 1e-8 / 60.0, 1e-14);
}

TEST(NmeaParserTest, AcceptsEachConstellationTalker) {
  const std::pair<const char*, Talker> talkers[] = {{"GP", Talker::kGps},     {"GN", Talker::kMultiGnss},
                                                    {"GL", Talker::kGlonass}, {"GA", Talker::kGalileo},
                                                    {"GB", Talker::kBeidou},  {"BD", Talker::kBeidouLegacy},
                                                    {"GQ", Talker::kQzss}};
  for (const auto& [code, talker] : talkers) {
    const Sentence sentence = parse_ok(with_checksum(std::string(code) + "HDT,274.07,T"));
    EXPECT_EQ(sentence.talker, talker) << code;
    EXPECT_EQ(talker_code(sentence.talker), code);
  }
}

TEST(NmeaParserTest, DecodesRtkFloatAndFixedQualities) {
  const auto fixed = std::get<GgaData>(parse_ok(with_checksum("GPGGA,120000,4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,")).data);
  EXPECT_EQ(fixed.fix_quality, FixQuality::kRtkFixed);
  const auto floating = std::get<GgaData>(parse_ok(with_checksum("GPGGA,,4807.038,N,01131.000,E,5,08,0.9,545.4,M,46.9,M,,")).data);
  EXPECT_EQ(floating.fix_quality, FixQuality::kRtkFloat);
}

TEST(NmeaParserTest, GgaWithoutFixHasNoPosition) {
  const Sentence sentence = parse_ok(with_checksum("GPGGA,,,,,,0,00,99.99,,,,,,"));
  const auto& gga = std::get<GgaData>(sentence.data);
  EXPECT_EQ(gga.fix_quality, FixQuality::kInvalid);
  EXPECT_FALSE(gga.time.has_value());
  EXPECT_FALSE(gga.lat_deg.has_value());
  EXPECT_FALSE(gga.lon_deg.has_value());
  EXPECT_FALSE(gga.alt_msl_m.has_value());
  EXPECT_EQ(*gga.satellites_used, 0);
  EXPECT_DOUBLE_EQ(*gga.hdop, 99.99);
}

TEST(NmeaParserTest, SouthAndWestAreNegative) {
  const auto gga = std::get<GgaData>(parse_ok(with_checksum("GPGGA,120000,3351.5000,S,15112.6000,W,1,08,0.9,5.0,M,20.0,M,,")).data);
  EXPECT_NEAR(*gga.lat_deg, -(33.0 + 51.5 / 60.0), 1e-12);
  EXPECT_NEAR(*gga.lon_deg, -(151.0 + 12.6 / 60.0), 1e-12);
}

TEST(NmeaParserTest, DecodesEveryRmcField) {
  const Sentence sentence =
      parse_ok("$GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,124.888,180320,11.5985,E,D*3F");
  const auto& rmc = std::get<RmcData>(sentence.data);
  EXPECT_EQ(*rmc.time, (UtcTime{13, 28, 19, 600'000'000}));
  EXPECT_TRUE(rmc.valid);
  EXPECT_NEAR(*rmc.lat_deg, 41.0 + 34.49795459 / 60.0, 1e-13);
  EXPECT_NEAR(*rmc.lon_deg, -(93.0 + 45.03431408 / 60.0), 1e-13);
  EXPECT_DOUBLE_EQ(*rmc.speed_mps, 0.148 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(*rmc.track_deg, 124.888);
  EXPECT_EQ(*rmc.date, (UtcDate{2020, 3, 18}));
  EXPECT_DOUBLE_EQ(*rmc.magnetic_variation_deg, 11.5985);
  EXPECT_EQ(*rmc.mode, ModeIndicator::kDifferential);
  EXPECT_FALSE(rmc.navigational_status.has_value());
}

TEST(NmeaParserTest, RmcNmea41CarriesNavigationalStatusAndWestVariation) {
  const auto rmc = std::get<RmcData>(parse_ok(with_checksum("GNRMC,014500.00,V,,,,,,,231221,3.1,W,N,V")).data);
  EXPECT_FALSE(rmc.valid);
  EXPECT_FALSE(rmc.lat_deg.has_value());
  EXPECT_FALSE(rmc.speed_mps.has_value());
  EXPECT_DOUBLE_EQ(*rmc.magnetic_variation_deg, -3.1);
  EXPECT_EQ(*rmc.mode, ModeIndicator::kNotValid);
  EXPECT_EQ(*rmc.navigational_status, 'V');
}

TEST(NmeaParserTest, DecodesVtgSpeedFromKnotsElseKmh) {
  const auto vtg = std::get<VtgData>(parse_ok("$GNVTG,,T,,M,0.013,N,0.024,K,D*3C").data);
  EXPECT_FALSE(vtg.track_deg.has_value());
  EXPECT_DOUBLE_EQ(*vtg.speed_mps, 0.013 * 1852.0 / 3600.0);
  EXPECT_EQ(*vtg.mode, ModeIndicator::kDifferential);
  const auto kmh_only = std::get<VtgData>(parse_ok(with_checksum("GPVTG,054.7,T,034.4,M,,N,36.0,K")).data);
  EXPECT_DOUBLE_EQ(*kmh_only.track_deg, 54.7);
  EXPECT_DOUBLE_EQ(*kmh_only.magnetic_track_deg, 34.4);
  EXPECT_DOUBLE_EQ(*kmh_only.speed_mps, 10.0);
}

TEST(NmeaParserTest, DecodesGstErrorEllipse) {
  const auto gst = std::get<GstData>(parse_ok(with_checksum("GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031")).data);
  EXPECT_EQ(*gst.time, (UtcTime{17, 28, 14, 0}));
  EXPECT_DOUBLE_EQ(*gst.rms_m, 0.006);
  EXPECT_DOUBLE_EQ(*gst.semi_major_sigma_m, 0.023);
  EXPECT_DOUBLE_EQ(*gst.semi_minor_sigma_m, 0.020);
  EXPECT_DOUBLE_EQ(*gst.semi_major_orientation_deg, 273.6);
  EXPECT_DOUBLE_EQ(*gst.lat_sigma_m, 0.023);
  EXPECT_DOUBLE_EQ(*gst.lon_sigma_m, 0.020);
  EXPECT_DOUBLE_EQ(*gst.alt_sigma_m, 0.031);
}

TEST(NmeaParserTest, DecodesGsaSatellitesDopsAndSystem) {
  const auto gsa = std::get<GsaData>(parse_ok("$GNGSA,A,3,70,78,82,79,88,81,69,,,,,,0.98,0.49,0.84,2*08").data);
  EXPECT_EQ(gsa.selection_mode, 'A');
  EXPECT_EQ(gsa.fix_type, 3);
  ASSERT_EQ(gsa.satellite_count, 7);
  EXPECT_EQ(gsa.satellite_ids[0], 70);
  EXPECT_EQ(gsa.satellite_ids[6], 69);
  EXPECT_DOUBLE_EQ(*gsa.pdop, 0.98);
  EXPECT_DOUBLE_EQ(*gsa.hdop, 0.49);
  EXPECT_DOUBLE_EQ(*gsa.vdop, 0.84);
  EXPECT_EQ(*gsa.system_id, 2);
}

TEST(NmeaParserTest, DecodesHdtHeading) {
  const auto hdt = std::get<HdtData>(parse_ok("$GPHDT,274.07,T*03").data);
  EXPECT_DOUBLE_EQ(*hdt.heading_deg, 274.07);
}

TEST(NmeaParserTest, AcceptsLowercaseChecksumAndLineTerminators) {
  const auto gsa_line = std::string("$GNGSA,A,3,70,78,82,79,88,81,69,,,,,,0.98,0.49,0.84,2*08");
  parse_ok(gsa_line + "\r\n");
  parse_ok(gsa_line + "\n");
  parse_ok("$GPHDT,28.5,T*0a");
}

TEST(NmeaParserTest, RejectsBadChecksum) {
  EXPECT_EQ(parse("$GPHDT,274.07,T*04").status, NmeaStatus::kBadChecksum);
  EXPECT_EQ(parse("$GPHDT,274.07,T*0G").status, NmeaStatus::kBadChecksum);
  EXPECT_EQ(parse("$GPHDT,274.07,T*033").status, NmeaStatus::kBadChecksum);
}

TEST(NmeaParserTest, RejectsMissingChecksum) {
  EXPECT_EQ(parse("$GPHDT,274.07,T").status, NmeaStatus::kMissingChecksum);
}

TEST(NmeaParserTest, RejectsUnknownSentencesAndProprietaryOnes) {
  EXPECT_EQ(parse("$GPTXT,01,01,02,ANTSTATUS=OK*3B").status, NmeaStatus::kUnknownSentence);
  // u-blox PUBX,00: more fields than any decoded sentence, still unknown rather than malformed.
  EXPECT_EQ(parse(with_checksum("PUBX,00,081350.00,4717.113210,N,00833.915187,E,546.589,G3,2.1,2.0,0.007,77.52,0.007,,0.92,"
                                "1.19,0.77,9,0,0")).status,
            NmeaStatus::kUnknownSentence);
  // 'P' opens a proprietary address even when a standard formatter follows.
  EXPECT_EQ(parse(with_checksum("PXHDT,274.07,T")).status, NmeaStatus::kUnknownSentence);
  EXPECT_EQ(parse(with_checksum("GPHD,274.07,T")).status, NmeaStatus::kUnknownSentence);
  EXPECT_EQ(parse(with_checksum("gpHDT,274.07,T")).status, NmeaStatus::kUnknownSentence);
  EXPECT_EQ(parse(with_checksum("G1HDT,274.07,T")).status, NmeaStatus::kUnknownSentence);
}

TEST(NmeaParserTest, RejectsMalformedFieldNamingIt) {
  const auto quality_9 = parse(with_checksum("GPGGA,120000,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,"));
  EXPECT_EQ(quality_9.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(quality_9.field, 6);
  const auto minutes_61 = parse(with_checksum("GPGGA,120000,4861.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
  EXPECT_EQ(minutes_61.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(minutes_61.field, 2);
  const auto lat_without_lon = parse(with_checksum("GPGGA,120000,4807.038,N,,,1,08,0.9,545.4,M,46.9,M,,"));
  EXPECT_EQ(lat_without_lon.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(lat_without_lon.field, 4);
  const auto altitude_in_feet = parse(with_checksum("GPGGA,120000,4807.038,N,01131.000,E,1,08,0.9,545.4,F,46.9,M,,"));
  EXPECT_EQ(altitude_in_feet.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(altitude_in_feet.field, 10);
  const auto rmc_status_x = parse(with_checksum("GPRMC,120000,X,4807.038,N,01131.000,E,0.1,1.0,010120,,"));
  EXPECT_EQ(rmc_status_x.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(rmc_status_x.field, 2);
  const auto heading_360 = parse(with_checksum("GPHDT,360.0,T"));
  EXPECT_EQ(heading_360.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(heading_360.field, 1);
}

TEST(NmeaParserTest, RejectsTooManyFieldsAsMalformed) {
  const auto extra = parse(with_checksum("GPHDT,274.07,T,1"));
  EXPECT_EQ(extra.status, NmeaStatus::kMalformedField);
  EXPECT_EQ(extra.field, 3);
  EXPECT_EQ(parse(with_checksum(std::string("GPGSA").append(30, ','))).status, NmeaStatus::kMalformedField);
}

TEST(NmeaParserTest, RejectsTruncatedSentenceNamingTheFirstMissingField) {
  const auto short_gga = parse(with_checksum("GPGGA,120000,4807.038,N,01131.000,E,1,08"));
  EXPECT_EQ(short_gga.status, NmeaStatus::kTruncated);
  EXPECT_EQ(short_gga.field, 8);
  EXPECT_EQ(parse("$GPHDT,274.07,T*0").status, NmeaStatus::kTruncated);
  EXPECT_EQ(parse("$GPHDT,274.07,T*").status, NmeaStatus::kTruncated);
}

TEST(NmeaParserTest, RejectsTooLong) {
  const std::string line = with_checksum(std::string("GPHDT,274.07,T").append(kMaxSentenceChars, '0'));
  EXPECT_EQ(parse(line).status, NmeaStatus::kTooLong);
}

TEST(NmeaParserTest, RejectsNonAscii) {
  EXPECT_EQ(parse("$GPHDT,274.\xB0" "7,T*03").status, NmeaStatus::kNonAscii);
  EXPECT_EQ(parse(std::string_view("$GPHDT,274.07\0,T*03", 19)).status, NmeaStatus::kNonAscii);
}

TEST(NmeaParserTest, RejectsLineWithoutStartDelimiter) {
  EXPECT_EQ(parse("GPHDT,274.07,T*03").status, NmeaStatus::kNoStartDelimiter);
  EXPECT_EQ(parse("").status, NmeaStatus::kNoStartDelimiter);
}

TEST(NmeaParserTest, ParsingAllocatesNothing) {
  const std::string lines[] = {kTrimbleRtkGga, "$GNGSA,A,3,70,78,82,79,88,81,69,,,,,,0.98,0.49,0.84,2*08",
                               "$GPHDT,274.07,T*04", "$GNVTG,,T,,M,0.013,N,0.024,K,D*3C"};
  Sentence sentence;
  const testing::AllocationCounter counter;
  for (int repeat = 0; repeat < 100; ++repeat) {
    for (const auto& line : lines) parse_nmea_sentence(line, sentence);
  }
  EXPECT_EQ(counter.allocations(), 0U);
}

}  // namespace
}  // namespace hitch::gps

namespace hitch::gps {
namespace {

// Found by the fuzzer: only one line terminator is stripped, so a garbled tail of extra
// carriage returns is refused instead of passing as a good sentence.
TEST(NmeaParserTest, OneLineTerminatorIsStrippedAndExtraCarriageReturnsAreRefused) {
  const std::string gga(kTrimbleRtkGga);
  Sentence sentence;
  EXPECT_EQ(parse_nmea_sentence(gga + "\r\n", sentence).status, NmeaStatus::kOk);
  EXPECT_EQ(parse_nmea_sentence(gga + "\n", sentence).status, NmeaStatus::kOk);
  EXPECT_NE(parse_nmea_sentence(gga + "\r\r\n", sentence).status, NmeaStatus::kOk);
  EXPECT_NE(parse_nmea_sentence(gga + std::string(100, '\r') + "\n", sentence).status, NmeaStatus::kOk);
}

}  // namespace
}  // namespace hitch::gps
