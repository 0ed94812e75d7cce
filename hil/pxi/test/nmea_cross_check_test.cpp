// The emulated receiver and the vehicle's GPS driver are written apart (NMEA writer, checksum,
// WGS-84 conversion); these tests hold the two against each other, so that a bug on either
// side fails here instead of cancelling out in a HIL run.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string_view>
#include <variant>

#include "components/gps/enu.hpp"
#include "components/gps/nmea_parser.hpp"
#include "hil/pxi/nmea_sentence_writer.hpp"
#include "hil/pxi/wgs84_frame.hpp"

namespace hitch::hil::pxi {
namespace {

ReceiverEpoch at(double lat_deg, double lon_deg) {
  ReceiverEpoch e;
  e.utc_seconds_of_day = 23 * 3600 + 59 * 60 + 59.99;
  e.date = {2014, 6, 12};
  e.lat_deg = lat_deg;
  e.lon_deg = lon_deg;
  e.alt_msl_m = 12.5;
  e.geoid_separation_m = 47.0;
  e.quality = contracts::FixQuality::kRtkFloat;
  e.satellites = 9;
  e.hdop = 1.6;
  e.correction_age_s = 2.0;
  e.sigma_m = 0.3;
  return e;
}

TEST(NmeaCrossCheckTest, EveryHemisphereAndMinuteEdgeParsesBackToTheWrittenPosition) {
  // Both signs, the equator and the antimeridian's neighbourhood, and minutes that round up.
  const double lats[] = {50.864, -33.8688, 0.0, 0.999999999999, -0.5, 89.9999, 12.016666666666};
  const double lons[] = {4.679, -4.679, 151.2093, -179.999999999, 179.99999, 0.0, -0.016666666666};
  for (const double lat : lats) {
    for (const double lon : lons) {
      std::array<char, 160> line{};
      const std::size_t n = write_gga(at(lat, lon), line);
      ASSERT_GT(n, 0u);
      gps::Sentence s;
      const auto result = gps::parse_nmea_sentence(std::string_view(line.data(), n), s);
      ASSERT_TRUE(result.ok()) << std::string_view(line.data(), n);
      const auto& gga = std::get<gps::GgaData>(s.data);
      EXPECT_NEAR(*gga.lat_deg, lat, 2e-10) << std::string_view(line.data(), n);  // 1e-8 minute
      EXPECT_NEAR(*gga.lon_deg, lon, 2e-10) << std::string_view(line.data(), n);
      EXPECT_EQ(gga.fix_quality, contracts::FixQuality::kRtkFloat);
      EXPECT_EQ(*gga.satellites_used, 9);
      EXPECT_DOUBLE_EQ(*gga.alt_msl_m, 12.5);
    }
  }
}

TEST(NmeaCrossCheckTest, TheDriverRefusesASentenceWhoseChecksumTheWriterGotWrong) {
  std::array<char, 160> line{};
  const std::size_t n = write_gga(at(50.864, 4.679), line);
  ASSERT_GT(n, 5u);
  gps::Sentence s;
  ASSERT_TRUE(gps::parse_nmea_sentence(std::string_view(line.data(), n), s).ok());
  // The last checksum digit, changed: the parser must see the mismatch.
  line[n - 3] = line[n - 3] == '0' ? '1' : '0';
  EXPECT_FALSE(gps::parse_nmea_sentence(std::string_view(line.data(), n), s).ok());
}

TEST(NmeaCrossCheckTest, TheHilsWgs84FrameAndTheDriversEnuFrameAgree) {
  const GeodeticPoint datum{50.864, 4.679, 60.0};
  const Wgs84Frame hil(datum);
  const gps::LocalEnuFrame driver(datum);
  for (double east = -2000.0; east <= 2000.0; east += 400.0) {
    for (double north = -2000.0; north <= 2000.0; north += 400.0) {
      for (const double up : {-5.0, 2.0, 150.0}) {
        const GeodeticPoint g = hil.to_geodetic(east, north, up);
        const gps::Enu back = driver.to_enu(g);
        EXPECT_NEAR(back.east_m, east, 1e-6);
        EXPECT_NEAR(back.north_m, north, 1e-6);
        EXPECT_NEAR(back.up_m, up, 1e-6);
      }
    }
  }
  // A point 1 km north is about 0.009 degrees of latitude there: not the identity.
  EXPECT_NEAR(hil.to_geodetic(0.0, 1000.0, 0.0).lat_deg - datum.lat_deg, 1000.0 / 111'200.0, 1e-4);
}

}  // namespace
}  // namespace hitch::hil::pxi
