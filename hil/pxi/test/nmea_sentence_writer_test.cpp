#include "hil/pxi/nmea_sentence_writer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string_view>
#include <variant>

#include "components/gps/nmea_parser.hpp"

namespace hitch::hil::pxi {
namespace {

ReceiverEpoch epoch() {
  ReceiverEpoch e;
  e.utc_seconds_of_day = 10 * 3600 + 5 * 60 + 7.25;
  e.date = {2014, 6, 12};
  e.lat_deg = 50.86401234567;
  e.lon_deg = -4.67901234567;
  e.alt_msl_m = 14.956;
  e.geoid_separation_m = 47.0;
  e.quality = gps::FixQuality::kRtkFixed;
  e.satellites = 16;
  e.hdop = 0.7;
  e.correction_age_s = 1.0;
  e.speed_mps = 1.0;
  e.track_deg = 90.0;
  e.sigma_m = 0.02;
  return e;
}

gps::Sentence parse(std::span<const char> line, std::size_t n) {
  gps::Sentence s;
  const auto result = gps::parse_nmea_sentence(std::string_view(line.data(), n), s);
  EXPECT_TRUE(result.ok()) << std::string_view(line.data(), n) << " status " << static_cast<int>(result.status);
  return s;
}

TEST(NmeaSentenceWriterTest, GgaRoundTripsThroughHitchsParser) {
  std::array<char, 160> line{};
  const std::size_t n = write_gga(epoch(), line);
  ASSERT_GT(n, 0u);
  EXPECT_EQ(std::string_view(line.data() + n - 2, 2), "\r\n");
  const auto gga = std::get<gps::GgaData>(parse(line, n).data);
  EXPECT_NEAR(*gga.lat_deg, 50.86401234567, 1e-9);  // 1e-8 minutes
  EXPECT_NEAR(*gga.lon_deg, -4.67901234567, 1e-9);
  EXPECT_EQ(gga.fix_quality, gps::FixQuality::kRtkFixed);
  EXPECT_EQ(*gga.satellites_used, 16);
  EXPECT_DOUBLE_EQ(*gga.hdop, 0.7);
  EXPECT_DOUBLE_EQ(*gga.alt_msl_m, 14.956);
  EXPECT_EQ(gga.time->hour, 10);
  EXPECT_EQ(gga.time->minute, 5);
  EXPECT_EQ(gga.time->second, 7);
  EXPECT_EQ(gga.time->nanosecond, 250'000'000u);
}

TEST(NmeaSentenceWriterTest, RmcAndGstRoundTrip) {
  std::array<char, 160> line{};
  std::size_t n = write_rmc(epoch(), line);
  const auto rmc = std::get<gps::RmcData>(parse(line, n).data);
  EXPECT_TRUE(rmc.valid);
  EXPECT_NEAR(*rmc.speed_mps, 1.0, 1e-3);
  EXPECT_EQ(*rmc.mode, gps::ModeIndicator::kRtkFixed);
  EXPECT_EQ(rmc.date->year, 2014);
  n = write_gst(epoch(), line);
  const auto gst = std::get<gps::GstData>(parse(line, n).data);
  EXPECT_DOUBLE_EQ(*gst.lat_sigma_m, 0.02);
  EXPECT_DOUBLE_EQ(*gst.alt_sigma_m, 0.04);
}

TEST(NmeaSentenceWriterTest, MinutesThatRoundUpCarryIntoTheDegree) {
  ReceiverEpoch e = epoch();
  e.lat_deg = 50.0 + 59.999999999 / 60.0;  // 59.999999999 minutes rounds to 60.00000000
  std::array<char, 160> line{};
  const std::size_t n = write_gga(e, line);
  EXPECT_NE(std::string_view(line.data(), n).find(",5100.00000000,N,"), std::string_view::npos)
      << std::string_view(line.data(), n);
}

TEST(NmeaSentenceWriterTest, NoFixWritesEmptyPositionAndQualityZero) {
  ReceiverEpoch e = epoch();
  e.quality = gps::FixQuality::kInvalid;
  std::array<char, 160> line{};
  std::size_t n = write_gga(e, line);
  const auto gga = std::get<gps::GgaData>(parse(line, n).data);
  EXPECT_FALSE(gga.lat_deg.has_value());
  EXPECT_EQ(gga.fix_quality, gps::FixQuality::kInvalid);
  n = write_rmc(e, line);
  EXPECT_FALSE(std::get<gps::RmcData>(parse(line, n).data).valid);
}

TEST(NmeaSentenceWriterTest, RefusesABufferTooSmall) {
  std::array<char, 40> line{};
  EXPECT_EQ(write_gga(epoch(), line), 0u);
}

}  // namespace
}  // namespace hitch::hil::pxi
