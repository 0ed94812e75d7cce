// The emulated receivers' UTC: a scenario's start_utc (a fixed default after 2017, so gpsd does
// not take the date for a GPS week rollover), the calendar arithmetic, and the date written.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "components/gps/nmea_framer.hpp"
#include "components/gps/nmea_parser.hpp"
#include "hil/pxi/gps_receiver_emulator.hpp"
#include "hil/pxi/test/memory_sink.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace {

TEST(ReceiverDateTest, CalendarDaysRoundTripAcrossLeapYearsAndCenturies) {
  EXPECT_EQ(utc_date_of_day(0), (gps::UtcDate{1970, 1, 1}));
  EXPECT_EQ(utc_date_of_day(11016), (gps::UtcDate{2000, 2, 29}));
  EXPECT_EQ(utc_date_of_day(19886), (gps::UtcDate{2024, 6, 12}));
  EXPECT_EQ(utc_date_of_day(-1), (gps::UtcDate{1969, 12, 31}));
  for (std::int64_t day = 3652; day < 40000; day += 37) {  // 1980 ... 2079
    EXPECT_EQ(days_since_epoch_of(utc_date_of_day(day)), day) << day;
  }
}

TEST(ReceiverDateTest, ParsesStartUtcAndRefusesWhatIsNotAUtcInstant) {
  EXPECT_EQ(parse_start_utc("2024-06-12T10:00:00Z"), kDefaultStartUtcUnixS);
  EXPECT_EQ(parse_start_utc("1970-01-01T00:00:00Z"), std::nullopt);  // before 1980
  EXPECT_EQ(parse_start_utc("2080-01-01T00:00:00Z"), std::nullopt);  // beyond RMC's two-digit year
  EXPECT_EQ(parse_start_utc("2023-02-29T00:00:00Z"), std::nullopt);
  EXPECT_EQ(parse_start_utc("2024-02-29T23:59:59Z"), 1709251199U);
  EXPECT_EQ(parse_start_utc("2024-06-12T10:00:00"), std::nullopt);       // no zone: local time is not meant
  EXPECT_EQ(parse_start_utc("2024-06-12T10:00:00+02:00"), std::nullopt);
  EXPECT_EQ(parse_start_utc("2024-06-12 10:00:00Z"), std::nullopt);
  EXPECT_EQ(parse_start_utc("2024-06-12T24:00:00Z"), std::nullopt);
}

TEST(ReceiverDateTest, ScenarioKeyStartUtcWithItsDefaultAndAnErrorNamingFileLineAndKey) {
  const auto by_default = load_scenario_text("name: d\n", "d.yaml");
  ASSERT_TRUE(by_default.ok());
  EXPECT_EQ(by_default.scenario->start_utc_unix_s, kDefaultStartUtcUnixS);
  const auto given = load_scenario_text("name: g\nstart_utc: 2031-12-31T23:59:50Z\n", "g.yaml");
  ASSERT_TRUE(given.ok());
  EXPECT_EQ(given.scenario->start_utc_unix_s, 1956527990U);
  const auto bad = load_scenario_text("name: b\nseed: 3\nstart_utc: 2031-13-01T00:00:00Z\n", "b.yaml");
  ASSERT_FALSE(bad.ok());
  ASSERT_EQ(bad.errors.size(), 1U);
  EXPECT_EQ(bad.errors[0].to_string().rfind("b.yaml:3: start_utc: must be a UTC time", 0), 0U) << bad.errors[0].to_string();
}

std::vector<gps::RmcData> rmcs_of(const std::string& bytes) {
  std::vector<gps::RmcData> out;
  gps::NmeaFramer framer;
  framer.feed(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), [&](const gps::FramedLine& line) {
    gps::Sentence s;
    if (line.kind == gps::FramedLineKind::kComplete && gps::parse_nmea_sentence(line.text, s).ok()) {
      if (const auto* rmc = std::get_if<gps::RmcData>(&s.data)) out.push_back(*rmc);
    }
  });
  return out;
}

TEST(ReceiverDateTest, TheReceiverWritesItsStartDateAndTurnsTheDateAtMidnight) {
  pxi::test::MemorySink sink;
  pxi::GpsReceiverConfig config;
  config.unix_time_at_zero_s = *parse_start_utc("2031-12-31T23:59:59Z");
  pxi::GpsReceiverEmulator receiver(config, &sink, nullptr);
  for (std::int64_t t_ns = 0; t_ns <= 2'000'000'000; t_ns += 10'000'000) receiver.tick(t_ns, 0.0, 0.0);
  const auto rmcs = rmcs_of(sink.bytes);
  ASSERT_GE(rmcs.size(), 30U);
  EXPECT_EQ(*rmcs.front().date, (gps::UtcDate{2031, 12, 31}));
  EXPECT_EQ(*rmcs.front().time, (gps::UtcTime{23, 59, 59, 0}));
  EXPECT_EQ(*rmcs.back().date, (gps::UtcDate{2032, 1, 1}));
  EXPECT_EQ(rmcs.back().time->hour, 0);
  for (const auto& rmc : rmcs) {
    const bool before_midnight = rmc.time->hour == 23;
    EXPECT_EQ(rmc.date->year, before_midnight ? 2031 : 2032);
  }
  // And by default: after 2017.
  pxi::test::MemorySink default_sink;
  pxi::GpsReceiverEmulator by_default(pxi::GpsReceiverConfig{}, &default_sink, nullptr);
  for (std::int64_t t_ns = 0; t_ns <= 200'000'000; t_ns += 10'000'000) by_default.tick(t_ns, 0.0, 0.0);
  const auto default_rmcs = rmcs_of(default_sink.bytes);
  ASSERT_FALSE(default_rmcs.empty());
  EXPECT_EQ(*default_rmcs.front().date, (gps::UtcDate{2024, 6, 12}));
  EXPECT_EQ(*default_rmcs.front().time, (gps::UtcTime{10, 0, 0, 0}));
}

}  // namespace
}  // namespace hitch::hil
