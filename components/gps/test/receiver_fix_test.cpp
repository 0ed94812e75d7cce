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

}  // namespace
}  // namespace hitch::gps
