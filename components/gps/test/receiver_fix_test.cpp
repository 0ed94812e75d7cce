#include "components/gps/receiver_fix.hpp"

#include <gtest/gtest.h>

#include "components/gps/nmea_parser.hpp"
#include "components/gps/test/nmea_test_support.hpp"

namespace hitch::gps {
namespace {

using namespace std::chrono_literals;

Sentence sentence(std::string_view body) {
  Sentence out;
  EXPECT_TRUE(parse_nmea_sentence(test::with_checksum(body), out).ok()) << body;
  return out;
}

TEST(ReceiverFixTrackerTest, HasNoFixBeforeTheFirstValidGga) {
  ReceiverFixTracker tracker;
  EXPECT_FALSE(tracker.fix_age_s(10s).has_value());
  tracker.update(sentence("GPRMC,120000,A,4807.038,N,01131.000,E,0.1,1.0,010120,,"), 1s);
  EXPECT_FALSE(tracker.last_fix().has_value());
  EXPECT_EQ(tracker.current_quality(), FixQuality::kInvalid);
}

TEST(ReceiverFixTrackerTest, FixAgeGrowsFromTheArrivalOfTheLastValidFix) {
  ReceiverFixTracker tracker;
  tracker.update(sentence("GNGGA,120000,4807.038,N,01131.000,E,4,12,0.7,545.4,M,46.9,M,1.0,0031"), 2s);
  ASSERT_TRUE(tracker.last_fix().has_value());
  EXPECT_EQ(tracker.last_fix()->quality, FixQuality::kRtkFixed);
  EXPECT_NEAR(tracker.last_fix()->lat_deg, 48.1173, 1e-12);
  EXPECT_DOUBLE_EQ(*tracker.fix_age_s(2500ms), 0.5);
}

TEST(ReceiverFixTrackerTest, InvalidGgaKeepsTheLastFixAndReportsNoQuality) {
  ReceiverFixTracker tracker;
  tracker.update(sentence("GNGGA,120000,4807.038,N,01131.000,E,5,12,0.7,545.4,M,46.9,M,1.0,0031"), 1s);
  tracker.update(sentence("GNGGA,120001,,,,,0,00,99.99,,,,,,"), 2s);
  EXPECT_EQ(tracker.current_quality(), FixQuality::kInvalid);
  ASSERT_TRUE(tracker.last_fix().has_value());
  EXPECT_EQ(tracker.last_fix()->quality, FixQuality::kRtkFloat);
  EXPECT_DOUBLE_EQ(*tracker.fix_age_s(3s), 2.0);
}


// GNS as NMEA 0183 4.11 defines it (field 6 one mode letter per constellation: GPS, GLONASS,
// Galileo, BeiDou, QZSS, NavIC) and receivers' manuals show it: a multi-constellation RTK fix
// (u-blox F9P with NMEA 4.11, Septentrio mosaic, NovAtel OEM7 send GN and one letter each).
TEST(ReceiverFixTrackerTest, GnsFeedsTheFixAsGgaDoes) {
  ReceiverFixTracker gns_tracker;
  ReceiverFixTracker gga_tracker;
  gns_tracker.update(sentence("GNGNS,120000.00,4807.0380,N,01131.0000,E,RRRR,24,0.6,545.4,46.9,1.0,0031,S"), 2s);
  gga_tracker.update(sentence("GNGGA,120000.00,4807.0380,N,01131.0000,E,4,24,0.6,545.4,M,46.9,M,1.0,0031"), 2s);
  ASSERT_TRUE(gns_tracker.last_fix().has_value());
  const GpsFix& gns = *gns_tracker.last_fix();
  const GpsFix& gga = *gga_tracker.last_fix();
  EXPECT_EQ(gns.quality, FixQuality::kRtkFixed);
  EXPECT_EQ(gns_tracker.current_quality(), FixQuality::kRtkFixed);
  EXPECT_EQ(gns.sentence, SentenceType::kGns);
  EXPECT_EQ(gga.sentence, SentenceType::kGga);
  EXPECT_EQ(gns.lat_deg, gga.lat_deg);
  EXPECT_EQ(gns.lon_deg, gga.lon_deg);
  EXPECT_EQ(gns.alt_msl_m, gga.alt_msl_m);
  EXPECT_EQ(gns.geoid_separation_m, gga.geoid_separation_m);
  EXPECT_EQ(gns.satellites_used, std::optional<std::uint8_t>(24));
  EXPECT_EQ(gns.satellites_used, gga.satellites_used);
  EXPECT_EQ(gns.hdop, std::optional<double>(0.6));
  EXPECT_EQ(gns.utc_time, gga.utc_time);
  EXPECT_DOUBLE_EQ(*gns_tracker.fix_age_s(2250ms), 0.25);
}

TEST(ReceiverFixTrackerTest, EachGnsModeLetterIsTheGgaQualityOfTheSameMeaning) {
  const std::pair<const char*, FixQuality> cases[] = {
      {"A", FixQuality::kGps},      {"D", FixQuality::kDgps},      {"P", FixQuality::kPps},
      {"R", FixQuality::kRtkFixed}, {"F", FixQuality::kRtkFloat},  {"E", FixQuality::kEstimated},
      {"M", FixQuality::kManual},   {"S", FixQuality::kSimulation}, {"N", FixQuality::kInvalid}};
  for (const auto& [mode, quality] : cases) {
    const std::string body = std::string("GPGNS,120000,4807.038,N,01131.000,E,") + mode + ",08,0.9,545.4,46.9,,";
    const auto fix = fix_sentence(sentence(body));
    ASSERT_TRUE(fix.has_value()) << mode;
    EXPECT_EQ(fix->quality, quality) << mode;
    EXPECT_EQ(fix->has_fix(), quality != FixQuality::kInvalid) << mode;
  }
}

// gpsd reads only the first (GPS) letter; a GNS whose first letter is N gives no position in
// gpsd (reported_position), so it gives no fix here either, whatever the other letters say.
TEST(ReceiverFixTrackerTest, GnsWithoutAFixKeepsTheLastFixAndReportsNoQuality) {
  ReceiverFixTracker tracker;
  tracker.update(sentence("GNGNS,120000,4807.038,N,01131.000,E,FF,12,0.7,545.4,46.9,,"), 1s);
  ASSERT_EQ(tracker.current_quality(), FixQuality::kRtkFloat);
  for (const char* no_fix : {"GNGNS,120001,4807.038,N,01131.000,E,NR,12,0.7,545.4,46.9,,",
                             "GNGNS,120002,,,,,NN,00,,,,,",
                             "GNGNS,120003,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,,U",
                             "GNGNS,120004,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,,V",
                             "GNGNS,120005,,,,,AA,04,2.0,,,,"}) {
    tracker.update(sentence(no_fix), 2s);
    EXPECT_EQ(tracker.current_quality(), FixQuality::kInvalid) << no_fix;
  }
  ASSERT_TRUE(tracker.last_fix().has_value());
  EXPECT_EQ(tracker.last_fix()->quality, FixQuality::kRtkFloat);
  EXPECT_DOUBLE_EQ(*tracker.fix_age_s(3s), 2.0);
  // Safe and caution are fixes (NMEA 4.10 navigational status).
  tracker.update(sentence("GNGNS,120006,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,,C"), 3s);
  EXPECT_EQ(tracker.current_quality(), FixQuality::kRtkFixed);
}

// A receiver configured to send GGA and GNS (u-blox can) reports each epoch twice: one fix,
// its age from the first of the two.
TEST(ReceiverFixTrackerTest, GgaAndGnsOfOneEpochAreOneFix) {
  ReceiverFixTracker tracker;
  tracker.update(sentence("GNGGA,120000.00,4807.038,N,01131.000,E,4,12,0.7,545.4,M,46.9,M,,"), 1000ms);
  tracker.update(sentence("GNGNS,120000.00,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,,S"), 1020ms);
  EXPECT_EQ(tracker.last_fix()->sentence, SentenceType::kGga);
  EXPECT_DOUBLE_EQ(*tracker.fix_age_s(1050ms), 0.05);
  tracker.update(sentence("GNGGA,120000.05,4807.038,N,01131.000,E,4,12,0.7,545.4,M,46.9,M,,"), 1050ms);
  EXPECT_DOUBLE_EQ(*tracker.fix_age_s(1050ms), 0.0);

  FixEpochFilter epochs;
  const auto gga = fix_sentence(sentence("GNGGA,120001.00,4807.038,N,01131.000,E,4,12,0.7,545.4,M,46.9,M,,"));
  const auto gns = fix_sentence(sentence("GNGNS,120001.00,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,"));
  const auto next_gns = fix_sentence(sentence("GNGNS,120001.05,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,"));
  EXPECT_FALSE(epochs.repeats_epoch(*gga));
  EXPECT_TRUE(epochs.repeats_epoch(*gns));
  EXPECT_FALSE(epochs.repeats_epoch(*next_gns));
  // The same sentence again is no repeat of another type: a receiver stuck on one epoch is
  // taken as it is (and its frozen time is the supervisor's to judge).
  EXPECT_FALSE(epochs.repeats_epoch(*next_gns));
  // Without a time nothing can be matched: every sentence counts.
  const auto untimed = fix_sentence(sentence("GNGNS,,4807.038,N,01131.000,E,RR,12,0.7,545.4,46.9,,"));
  EXPECT_FALSE(epochs.repeats_epoch(*untimed));
}

TEST(ReceiverFixTrackerTest, OnlyGgaAndGnsAreFixSentences) {
  EXPECT_FALSE(fix_sentence(sentence("GPRMC,120000,A,4807.038,N,01131.000,E,0.1,1.0,010120,,")).has_value());
  EXPECT_FALSE(fix_sentence(sentence("GPGLL,4807.038,N,01131.000,E,120000,A,A")).has_value());
}

}  // namespace
}  // namespace hitch::gps
