// Sentences laid out as receivers' manuals document them (u-blox M8/F9 interface descriptions,
// Septentrio's and NovAtel's NMEA references, Trimble's, the SiRF NMEA reference, MTK's NMEA
// packet manual), with checksums computed here: each test names the fields it is about and
// asserts what hitch decodes from them, what it warns about, and what it still refuses.
#include <gtest/gtest.h>

#include <string>

#include "components/gps/nmea_parser.hpp"
#include "components/gps/receiver_fix.hpp"
#include "components/gps/test/nmea_test_support.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::gps {
namespace {

using namespace std::chrono_literals;
using test::with_checksum;

Sentence decoded(const std::string& line) {
  Sentence sentence;
  const NmeaParseResult result = parse_nmea_sentence(line, sentence);
  EXPECT_EQ(result.status, NmeaStatus::kOk) << line << " -> " << describe(result.status) << " field "
                                            << static_cast<int>(result.field);
  return sentence;
}

NmeaParseResult result_of(const std::string& line) {
  Sentence sentence;
  return parse_nmea_sentence(line, sentence);
}

std::string encapsulated(std::string_view body) {
  std::string line = with_checksum(body);
  line[0] = '!';
  return line;
}

// --- GNS ------------------------------------------------------------------------------------

TEST(NmeaReceiverFormatsTest, DecodesUbloxGnsWithOneModePerConstellation) {
  // u-blox F9: GPS, GLONASS, Galileo, BeiDou modes, NMEA 4.11 navigational status.
  const Sentence s = decoded(with_checksum("GNGNS,103600.01,5114.51176,N,00012.29380,W,RRRR,14,0.68,111.2,45.6,1.0,0000,V"));
  ASSERT_EQ(s.type, SentenceType::kGns);
  EXPECT_EQ(s.talker, Talker::kMultiGnss);
  EXPECT_TRUE(s.warnings.empty());
  const auto& gns = std::get<GnsData>(s.data);
  EXPECT_EQ(*gns.time, (UtcTime{10, 36, 0, 10'000'000}));
  EXPECT_NEAR(*gns.lat_deg, 51.0 + 14.51176 / 60.0, 1e-12);
  EXPECT_NEAR(*gns.lon_deg, -(0.0 + 12.29380 / 60.0), 1e-12);
  ASSERT_EQ(gns.mode_count, 4);
  EXPECT_EQ(gns.modes[0], ModeIndicator::kRtkFixed);
  EXPECT_EQ(gns.modes[3], ModeIndicator::kRtkFixed);
  EXPECT_EQ(*gns.satellites_used, 14);
  EXPECT_DOUBLE_EQ(*gns.hdop, 0.68);
  EXPECT_DOUBLE_EQ(*gns.alt_msl_m, 111.2);
  EXPECT_DOUBLE_EQ(*gns.geoid_separation_m, 45.6);
  EXPECT_DOUBLE_EQ(*gns.dgps_age_s, 1.0);
  EXPECT_EQ(*gns.dgps_station_id, 0);
  EXPECT_EQ(*gns.navigational_status, 'V');
  // Status V (not valid for navigation): gpsd reports no position from it, nor does hitch.
  EXPECT_FALSE(reported_position(s).has_value());
}

TEST(NmeaReceiverFormatsTest, DecodesNovatelAndSeptentrioGnsBeforeNmea41) {
  // NovAtel OEM7 and Septentrio: 12 fields, modes for GPS, GLONASS and Galileo (N: not used).
  const Sentence novatel = decoded(with_checksum("GNGNS,220821.00,5106.9829234,N,11402.3004703,W,DDN,16,0.8,1064.205,-16.271,4.0,0131"));
  const auto& gns = std::get<GnsData>(novatel.data);
  EXPECT_TRUE(novatel.warnings.empty());
  ASSERT_EQ(gns.mode_count, 3);
  EXPECT_EQ(gns.modes[2], ModeIndicator::kNotValid);
  EXPECT_FALSE(gns.navigational_status.has_value());
  const auto position = reported_position(novatel);
  ASSERT_TRUE(position.has_value());  // the first (GPS) mode is D
  EXPECT_NEAR(position->lat_deg, 51.0 + 6.9829234 / 60.0, 1e-12);
  EXPECT_NEAR(position->lon_deg, -(114.0 + 2.3004703 / 60.0), 1e-12);

  const Sentence septentrio = decoded(with_checksum("GPGNS,141150.00,4629.5426987,N,00644.6103413,E,RR,17,0.6,421.83,48.28,1.2,0002"));
  EXPECT_EQ(std::get<GnsData>(septentrio.data).modes[1], ModeIndicator::kRtkFixed);
  ASSERT_TRUE(reported_position(septentrio).has_value());
}

TEST(NmeaReceiverFormatsTest, GnsWithoutAFixReportsNoPosition) {
  EXPECT_FALSE(reported_position(decoded(with_checksum("GNGNS,000005.00,,,,,NNNN,00,99.99,,,,,V"))).has_value());
  EXPECT_FALSE(reported_position(decoded(with_checksum("GNGNS,000005.00,5114.5,N,00012.3,W,NA,03,9.9,,,,"))).has_value());
  EXPECT_FALSE(reported_position(decoded(with_checksum("GNGNS,000005.00,5114.5,N,00012.3,W,,03,9.9,,,,"))).has_value());
  EXPECT_EQ(result_of(with_checksum("GNGNS,000005.00,5114.5,N,00012.3,W,AX,03,9.9,,,,")).field, 6);
}

// --- GLL ------------------------------------------------------------------------------------

TEST(NmeaReceiverFormatsTest, DecodesGllOfUbloxSirfAndOldReceivers) {
  // u-blox: with the NMEA 2.3 mode.
  const Sentence ublox = decoded(with_checksum("GPGLL,4717.11364,N,00833.91565,E,092321.00,A,A"));
  const auto& gll = std::get<GllData>(ublox.data);
  EXPECT_EQ(*gll.time, (UtcTime{9, 23, 21, 0}));
  EXPECT_TRUE(gll.valid);
  EXPECT_EQ(*gll.mode, ModeIndicator::kAutonomous);
  ASSERT_TRUE(reported_position(ublox).has_value());
  EXPECT_NEAR(reported_position(ublox)->lon_deg, 8.0 + 33.91565 / 60.0, 1e-12);

  // SiRF: NMEA 2.2, no mode: decoded as it is, no warning (six fields are that version's).
  const Sentence sirf = decoded(with_checksum("GPGLL,3723.2475,N,12158.3416,W,161229.487,A"));
  EXPECT_TRUE(sirf.warnings.empty());
  EXPECT_FALSE(std::get<GllData>(sirf.data).mode.has_value());
  ASSERT_TRUE(reported_position(sirf).has_value());

  // A receiver that sends the position only: decoded, warned, and no fix (no status A).
  const Sentence bare = decoded(with_checksum("GPGLL,3723.2475,N,12158.3416,W"));
  EXPECT_TRUE(bare.warnings.has(NmeaWarning::kMissingTrailingFields));
  EXPECT_FALSE(reported_position(bare).has_value());

  EXPECT_FALSE(reported_position(decoded(with_checksum("GPGLL,4717.11364,N,00833.91565,E,092321.00,V,N"))).has_value());
  EXPECT_FALSE(reported_position(decoded(with_checksum("GPGLL,4717.11364,N,00833.91565,E,092321.00,A,N"))).has_value());
}

// --- ZDA ------------------------------------------------------------------------------------

TEST(NmeaReceiverFormatsTest, DecodesZdaDateTimeAndZone) {
  const Sentence ublox = decoded(with_checksum("GPZDA,082710.00,16,09,2002,00,00"));
  const auto& zda = std::get<ZdaData>(ublox.data);
  EXPECT_EQ(*zda.time, (UtcTime{8, 27, 10, 0}));
  EXPECT_EQ(*zda.date, (UtcDate{2002, 9, 16}));
  EXPECT_EQ(*zda.local_zone_hours, 0);
  EXPECT_EQ(*zda.local_zone_minutes, 0);
  EXPECT_TRUE(ublox.warnings.empty());

  // Trimble: a negative local zone.
  EXPECT_EQ(*std::get<ZdaData>(decoded(with_checksum("GPZDA,172809.456,12,07,2026,-07,30")).data).local_zone_hours, -7);
  // A zone far outside any integer type is refused, not converted.
  EXPECT_EQ(result_of(with_checksum("GPZDA,172809.456,12,07,2026,99999999999999999999999999999999,30")).field, 5);
  // MTK and others leave the zone out.
  const Sentence no_zone = decoded(with_checksum("GNZDA,235959.00,31,12,2016"));
  EXPECT_EQ(*std::get<ZdaData>(no_zone.data).date, (UtcDate{2016, 12, 31}));
  EXPECT_TRUE(no_zone.warnings.has(NmeaWarning::kMissingTrailingFields));
  // Before the first fix u-blox sends time only.
  const Sentence no_date = decoded(with_checksum("GPZDA,000019.00,,,,00,00"));
  EXPECT_FALSE(std::get<ZdaData>(no_date.data).date.has_value());
  EXPECT_TRUE(no_date.warnings.empty());
  // 30 February: the date is reported missing and warned about; the time is kept.
  const Sentence bad_date = decoded(with_checksum("GPZDA,082710.00,30,02,2024,00,00"));
  EXPECT_FALSE(std::get<ZdaData>(bad_date.data).date.has_value());
  EXPECT_TRUE(std::get<ZdaData>(bad_date.data).time.has_value());
  EXPECT_TRUE(bad_date.warnings.has(NmeaWarning::kBadDate));
  EXPECT_EQ(result_of(with_checksum("GPZDA,082710.00,16,09,2002,14,00")).field, 5);
}

// --- GSV ------------------------------------------------------------------------------------

TEST(NmeaReceiverFormatsTest, DecodesGsvSatellitesOfSirfAndUblox) {
  // SiRF: four satellites a message.
  const Sentence sirf = decoded(with_checksum("GPGSV,2,1,07,07,79,048,42,02,51,062,43,26,36,256,42,27,27,138,42"));
  const auto& gsv = std::get<GsvData>(sirf.data);
  EXPECT_EQ(gsv.message_count, 2);
  EXPECT_EQ(gsv.message_number, 1);
  EXPECT_EQ(gsv.satellites_in_view, 7);
  ASSERT_EQ(gsv.satellite_count, 4);
  EXPECT_EQ(gsv.satellites[0].id, 7);
  EXPECT_EQ(*gsv.satellites[0].elevation_deg, 79);
  EXPECT_EQ(*gsv.satellites[0].azimuth_deg, 48);
  EXPECT_EQ(*gsv.satellites[0].snr_dbhz, 42);
  EXPECT_EQ(gsv.satellites[3].id, 27);
  EXPECT_FALSE(gsv.signal_id.has_value());

  // u-blox F9 (NMEA 4.11): untracked satellites without SNR, unknown positions, a signal id.
  const Sentence f9 = decoded(with_checksum("GAGSV,2,2,07,27,,,17,30,45,,,33,12,301,,7"));
  const auto& last = std::get<GsvData>(f9.data);
  ASSERT_EQ(last.satellite_count, 3);
  EXPECT_FALSE(last.satellites[0].elevation_deg.has_value());
  EXPECT_EQ(*last.satellites[0].snr_dbhz, 17);
  EXPECT_FALSE(last.satellites[1].snr_dbhz.has_value());
  EXPECT_EQ(*last.signal_id, 7);
  // MTK pads the last message with empty groups; a message with no satellite is valid too.
  EXPECT_EQ(std::get<GsvData>(decoded(with_checksum("GPGSV,3,3,09,32,15,049,,,,,,,,,,,,,")).data).satellite_count, 1);
  EXPECT_EQ(std::get<GsvData>(decoded(with_checksum("GLGSV,1,1,00")).data).satellite_count, 0);
  // A message number beyond the count, an elevation beyond 90 degrees, a cut satellite group.
  EXPECT_EQ(result_of(with_checksum("GPGSV,2,3,07,07,79,048,42")).field, 2);
  EXPECT_EQ(result_of(with_checksum("GPGSV,2,1,07,07,91,048,42")).field, 5);
  // Far outside any integer type (a fuzzer's find): refused, not converted.
  EXPECT_EQ(result_of(with_checksum("GPGSV,2,1,07,07,37777777777777777777777777777777,048,42")).field, 5);
  EXPECT_EQ(result_of(with_checksum("GPGSV,2,1,07,07,-1e40,048,42")).field, 5);
  EXPECT_EQ(result_of(with_checksum("GPGSV,2,1,07,07,79")).status, NmeaStatus::kTruncated);
}

// --- Talkers, delimiters, encapsulation ---------------------------------------------------------

TEST(NmeaReceiverFormatsTest, AcceptsAnyTwoLetterTalkerAndWarnsWhenItIsNoGnss) {
  // An integrated INS (NovAtel SPAN, SBG) sends its blended fix as $INGGA / $INRMC.
  const Sentence ins = decoded(with_checksum("INGGA,123519.00,4807.0380000,N,01131.0000000,E,1,08,0.9,545.4,M,46.9,M,,"));
  EXPECT_EQ(ins.talker, Talker::kOther);
  EXPECT_EQ(ins.talker_letters(), "IN");
  EXPECT_TRUE(ins.warnings.has(NmeaWarning::kNonGnssTalker));
  ASSERT_TRUE(reported_position(ins).has_value());
  // QZSS under both of its talker ids, NavIC as GI: constellations, no warning.
  EXPECT_EQ(decoded(with_checksum("QZGSV,1,1,01,193,61,130,40")).talker, Talker::kQzss);
  EXPECT_EQ(decoded(with_checksum("GQGSV,1,1,01,193,61,130,40")).talker, Talker::kQzss);
  const Sentence navic = decoded(with_checksum("GIRMC,120000,A,4807.038,N,01131.000,E,0.1,1.0,010120,,,A"));
  EXPECT_EQ(navic.talker, Talker::kNavic);
  EXPECT_TRUE(navic.warnings.empty());
}

TEST(NmeaReceiverFormatsTest, ReadsADoubledStartDelimiterAndStillChecksTheChecksum) {
  const std::string rmc = with_checksum("GNRMC,083559.00,A,4717.11437,N,00833.91522,E,0.004,77.52,091202,,,A");
  const Sentence doubled = decoded("$" + rmc);
  EXPECT_TRUE(doubled.warnings.has(NmeaWarning::kDoubledStartDelimiter));
  EXPECT_NEAR(reported_position(doubled)->lat_deg, 47.0 + 17.11437 / 60.0, 1e-12);
  std::string corrupted = "$" + rmc;
  corrupted[20] = corrupted[20] == '1' ? '2' : '1';
  EXPECT_EQ(result_of(corrupted).status, NmeaStatus::kBadChecksum);
  // One extra delimiter is read; a third is part of the body, and the checksum refuses it.
  EXPECT_EQ(result_of("$$" + rmc).status, NmeaStatus::kBadChecksum);
}

TEST(NmeaReceiverFormatsTest, CountsEncapsulatedSentencesAsValidButUnused) {
  EXPECT_EQ(result_of(encapsulated("AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0")).status, NmeaStatus::kEncapsulated);
  EXPECT_EQ(result_of(encapsulated("AIVDO,1,1,,,B5NJ;PP005l4ot5Isbl03wsUkP06,0")).status, NmeaStatus::kEncapsulated);
  EXPECT_FALSE(is_rejection(NmeaStatus::kEncapsulated));
  // The same checks as any sentence first.
  std::string bad = encapsulated("AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0");
  bad.back() = bad.back() == '0' ? '1' : '0';
  EXPECT_EQ(result_of(bad).status, NmeaStatus::kBadChecksum);
  EXPECT_EQ(result_of("!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0").status, NmeaStatus::kMissingChecksum);
  EXPECT_EQ(result_of("!AIVDM,1,1,,A,15RT\xB0gt0PAso,0*00").status, NmeaStatus::kNonAscii);
}

// --- Empty and missing fields ---------------------------------------------------------------------

TEST(NmeaReceiverFormatsTest, GgaWithEmptyOptionalFieldsKeepsItsPosition) {
  // SiRF before 2.2: no altitude; MTK: one-digit satellite count; u-blox before the fix is
  // complete: no satellites or HDOP. All standard, none warned about.
  const Sentence sirf = decoded(with_checksum("GPGGA,002153.000,3342.6618,N,11751.3858,W,1,10,1.2,,M,,M,,0000"));
  EXPECT_TRUE(sirf.warnings.empty());
  EXPECT_FALSE(std::get<GgaData>(sirf.data).alt_msl_m.has_value());
  const Sentence mtk = decoded(with_checksum("GPGGA,064951.000,2307.1256,N,12016.4438,E,1,8,0.95,39.9,M,17.8,M,,"));
  EXPECT_EQ(*std::get<GgaData>(mtk.data).satellites_used, 8);
  const Sentence sparse = decoded(with_checksum("GPGGA,092725.00,4717.11399,N,00833.91590,E,1,,,,,,,,"));
  EXPECT_TRUE(reported_position(sparse).has_value());
  EXPECT_FALSE(std::get<GgaData>(sparse.data).hdop.has_value());
}

TEST(NmeaReceiverFormatsTest, GgaWithAnEmptyQualityKeepsThePositionButNotTheFix) {
  const Sentence s = decoded(with_checksum("GPGGA,092725.00,4717.11399,N,00833.91590,E,,08,1.01,499.6,M,48.0,M,,"));
  EXPECT_TRUE(s.warnings.has(NmeaWarning::kMissingFixQuality));
  EXPECT_EQ(std::get<GgaData>(s.data).fix_quality, FixQuality::kInvalid);
  ASSERT_TRUE(reported_position(s).has_value());  // as gpsd reports it
  // The vehicle's gate stays strict: a fix of unknown quality is no fix.
  ReceiverFixTracker tracker;
  tracker.update(s, 1s);
  EXPECT_FALSE(tracker.last_fix().has_value());
  EXPECT_EQ(tracker.current_quality(), FixQuality::kInvalid);
  // Quality 0 is "no fix", not "unknown": no position, no warning.
  const Sentence no_fix = decoded(with_checksum("GPGGA,092725.00,4717.11399,N,00833.91590,E,0,00,99.99,,,,,,"));
  EXPECT_TRUE(no_fix.warnings.empty());
  EXPECT_FALSE(reported_position(no_fix).has_value());
}

TEST(NmeaReceiverFormatsTest, GgaWithoutItsDgpsFieldsOrUnitsIsReadAndWarned) {
  const Sentence short_gga = decoded(with_checksum("GPGGA,161229.487,3723.2475,N,12158.3416,W,1,07,1.0,9.0,M,,M"));
  EXPECT_TRUE(short_gga.warnings.has(NmeaWarning::kMissingTrailingFields));
  EXPECT_DOUBLE_EQ(*std::get<GgaData>(short_gga.data).alt_msl_m, 9.0);
  const Sentence no_units = decoded(with_checksum("GPGGA,161229.487,3723.2475,N,12158.3416,W,1,07,1.0,9.0,,-34.2,,,"));
  EXPECT_TRUE(no_units.warnings.has(NmeaWarning::kMissingUnit));
  EXPECT_DOUBLE_EQ(*std::get<GgaData>(no_units.data).geoid_separation_m, -34.2);
  // Feet are not metres: still refused.
  EXPECT_EQ(result_of(with_checksum("GPGGA,161229.487,3723.2475,N,12158.3416,W,1,07,1.0,9.0,F,,,,")).field, 10);
  // Fewer than the twelve fields that carry the position and altitude units: truncated.
  EXPECT_EQ(result_of(with_checksum("GPGGA,161229.487,3723.2475,N,12158.3416,W,1,07,1.0,9.0,M")).status, NmeaStatus::kTruncated);
}

TEST(NmeaReceiverFormatsTest, RmcWithABadDateKeepsThePositionAndReportsTheDateMissing) {
  const Sentence s = decoded(with_checksum("GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,124.888,1803200,11.5985,E,D"));
  EXPECT_TRUE(s.warnings.has(NmeaWarning::kBadDate));
  const auto& rmc = std::get<RmcData>(s.data);
  EXPECT_FALSE(rmc.date.has_value());
  EXPECT_TRUE(rmc.time.has_value());
  EXPECT_NEAR(reported_position(s)->lat_deg, 41.0 + 34.49795459 / 60.0, 1e-12);
  EXPECT_TRUE(decoded(with_checksum("GPRMC,120000,A,4807.038,N,01131.000,E,0.1,1.0,310220,,")).warnings.has(NmeaWarning::kBadDate));
  // MTK before its first fix: void, no position reported even though the fields parse.
  EXPECT_FALSE(reported_position(decoded(with_checksum("GPRMC,064951.000,V,2307.1256,N,12016.4438,E,0.03,165.48,260406,3.05,W,N"))).has_value());
  // A SiRF RMC without magnetic variation or mode is NMEA 2.2: no warning.
  EXPECT_TRUE(decoded(with_checksum("GPRMC,161229.487,A,3723.2475,N,12158.3416,W,0.13,309.62,120598,,")).warnings.empty());
  // RMC ending at its date: read, warned.
  EXPECT_TRUE(decoded(with_checksum("GPRMC,161229.487,A,3723.2475,N,12158.3416,W,0.13,309.62,120598"))
                  .warnings.has(NmeaWarning::kMissingTrailingFields));
}

// --- Still refused -----------------------------------------------------------------------------

TEST(NmeaReceiverFormatsTest, LeniencyNeverAcceptsAPositionOutOfRangeOrAGarbledLine) {
  EXPECT_EQ(result_of(with_checksum("GNGNS,103600.01,9114.51176,N,00012.29380,W,AA,14,0.68,111.2,45.6,,,S")).field, 2);
  EXPECT_EQ(result_of(with_checksum("GPGLL,4717.11364,N,18033.91565,E,092321.00,A,A")).field, 3);
  EXPECT_EQ(result_of(with_checksum("INGGA,123519.00,4807.038,N,18100.000,E,1,08,0.9,545.4,M,46.9,M,,")).field, 4);
  EXPECT_EQ(result_of(with_checksum("GNRMC,083559.00,A,4717.11437,S,00833.91522,X,0.004,77.52,xx1202,,,A")).field, 5);
  EXPECT_EQ(result_of("$" + with_checksum("GPGLL,4717.11364,N,00833.91565,E,092321.00,A,A").substr(0, 40)).status,
            NmeaStatus::kMissingChecksum);
  EXPECT_EQ(result_of(with_checksum(std::string("GNGNS,103600.01,5114.51176,N,00012.29380,W,AA,14,0.68,").append(80, '1'))).status,
            NmeaStatus::kTooLong);
}

TEST(NmeaReceiverFormatsTest, DecodingTheNewSentencesAllocatesNothing) {
  const std::string lines[] = {with_checksum("GNGNS,103600.01,5114.51176,N,00012.29380,W,RRRR,14,0.68,111.2,45.6,1.0,0000,V"),
                               with_checksum("GPGLL,4717.11364,N,00833.91565,E,092321.00,A,A"),
                               with_checksum("GPZDA,082710.00,16,09,2002,00,00"),
                               with_checksum("GAGSV,2,2,07,27,,,17,30,45,,,33,12,301,,7"),
                               "$" + with_checksum("INRMC,083559.00,A,4717.11437,N,00833.91522,E,0.004,77.52,xx1202,,,A"),
                               encapsulated("AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0")};
  Sentence sentence;
  const testing::AllocationCounter counter;
  for (int repeat = 0; repeat < 100; ++repeat) {
    for (const auto& line : lines) parse_nmea_sentence(line, sentence);
  }
  EXPECT_EQ(counter.allocations(), 0U);
}

}  // namespace
}  // namespace hitch::gps

#include <thread>

#include "components/gps/serial_gps_driver.hpp"
#include "components/gps/test/pseudo_terminal.hpp"

namespace hitch::gps {
namespace {

// The vehicle's driver counts what it accepted in spite of (by warning) and the '!' sentences
// apart from its rejections, and its fix gate ignores a GGA of unknown quality.
TEST(NmeaReceiverFormatsTest, TheDriverCountsWarningsAndEncapsulatedSentences) {
  test::PseudoTerminal pty;
  SerialGpsDriver driver;
  SerialGpsConfig config;
  config.device_path = pty.slave_path();
  ASSERT_EQ(driver.configure(config), SerialGpsConfigError::kNone);
  std::chrono::nanoseconds now{0};
  driver.poll(now, nullptr);
  ASSERT_TRUE(driver.connected());
  const std::string stream =
      "$" + with_checksum("GNRMC,083559.00,A,4717.11437,N,00833.91522,E,0.004,77.52,091202,,,A") + "\r\n" +
      with_checksum("INGGA,083559.00,4717.11437,N,00833.91522,E,,08,0.9,545.4,M,46.9,M,,") + "\r\n" +
      encapsulated("AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0") + "\r\n" +
      with_checksum("GPGGA,083559.00,4717.11437,N,00833.91522,E,1,08,0.9,545.4,M,46.9,M,,").substr(0, 60) + "*00\r\n";
  pty.write(stream);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (driver.counters().accepted + driver.counters().encapsulated + driver.counters().rejected_total() < 4 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
    now += 1ms;
    driver.poll(now, nullptr);
  }
  const SerialGpsCounters& counters = driver.counters();
  EXPECT_EQ(counters.accepted, 2U);
  EXPECT_EQ(counters.encapsulated, 1U);
  EXPECT_EQ(counters.rejected_total(), 1U);
  EXPECT_EQ(counters.rejected_for(NmeaStatus::kBadChecksum), 1U);
  EXPECT_EQ(counters.garbage_bytes, 0U);
  EXPECT_EQ(counters.warnings[static_cast<std::size_t>(NmeaWarning::kDoubledStartDelimiter)], 1U);
  EXPECT_EQ(counters.warnings[static_cast<std::size_t>(NmeaWarning::kNonGnssTalker)], 1U);
  EXPECT_EQ(counters.warnings[static_cast<std::size_t>(NmeaWarning::kMissingFixQuality)], 1U);
  EXPECT_EQ(counters.warnings[static_cast<std::size_t>(NmeaWarning::kBadDate)], 0U);
  EXPECT_FALSE(driver.fix().last_fix().has_value());
}

}  // namespace
}  // namespace hitch::gps
