#include "components/gps/enu.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace hitch::gps {
namespace {

constexpr double kRequirement_m = 1e-3;  // GPS-ENU-001: within 1 mm over 1 km
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kSemiMinorAxis_m = 6356752.314245179;  // WGS-84 b, NIMA TR8350.2 table 3.1

double distance_m(const Ecef& a, const Ecef& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m, a.z_m - b.z_m); }

// The Trimble receiver's site in the corpus (Iowa) and the u-blox one (Oregon).
const Geodetic kIowa{41.574965910, -93.750571901, 246.719};
const Geodetic kOregon{44.068843373, -121.314077962, 1108.563};

TEST(EnuTest, EcefOfAxisPointsIsTheEllipsoid) {
  const Ecef equator = geodetic_to_ecef({0.0, 0.0, 0.0});
  EXPECT_NEAR(equator.x_m, kWgs84SemiMajorAxis_m, 1e-9);
  EXPECT_NEAR(equator.y_m, 0.0, 1e-9);
  const Ecef east = geodetic_to_ecef({0.0, 90.0, 100.0});
  EXPECT_NEAR(east.y_m, kWgs84SemiMajorAxis_m + 100.0, 1e-9);
  const Ecef pole = geodetic_to_ecef({90.0, 0.0, 0.0});
  EXPECT_NEAR(pole.z_m, kSemiMinorAxis_m, 1e-6);
  EXPECT_NEAR(std::hypot(pole.x_m, pole.y_m), 0.0, 1e-6);
}

TEST(EnuTest, EcefToGeodeticInvertsAcrossLatitudesAndHeights) {
  for (double lat = -90.0; lat <= 90.0; lat += 7.5) {
    for (const double height : {-100.0, 0.0, 1130.0, 20'000.0}) {
      const Geodetic point{lat, -121.3, height};
      const Geodetic back = ecef_to_geodetic(geodetic_to_ecef(point));
      EXPECT_NEAR(back.lat_deg, lat, 1e-11) << lat << " " << height;
      EXPECT_NEAR(back.height_m, height, 1e-6) << lat << " " << height;
      if (std::abs(lat) < 90.0) {
        EXPECT_NEAR(back.lon_deg, -121.3, 1e-11);
      }
    }
  }
}

TEST(EnuTest, OriginIsZeroAndTheNormalIsUp) {
  const LocalEnuFrame frame(kIowa);
  const Enu origin = frame.to_enu(kIowa);
  EXPECT_NEAR(std::hypot(origin.east_m, origin.north_m, origin.up_m), 0.0, 1e-9);
  const Enu above = frame.to_enu({kIowa.lat_deg, kIowa.lon_deg, kIowa.height_m + 1000.0});
  EXPECT_NEAR(above.east_m, 0.0, 1e-9);
  EXPECT_NEAR(above.north_m, 0.0, 1e-9);
  EXPECT_NEAR(above.up_m, 1000.0, 1e-9);
}

TEST(EnuTest, PointOnTheSameParallelMatchesTheClosedForm) {
  // On the parallel through the origin (radius p = (N + h) cos(lat)), a longitude step d gives
  // east = p sin d, north = p sin(lat) (1 - cos d), up = -p cos(lat) (1 - cos d): an
  // independent derivation from the circle geometry, not the rotation the code applies.
  const LocalEnuFrame frame(kOregon);
  const double lat = kOregon.lat_deg * kRadPerDeg;
  const double e2 = kWgs84Flattening * (2.0 - kWgs84Flattening);
  const double n = kWgs84SemiMajorAxis_m / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  const double p = (n + kOregon.height_m) * std::cos(lat);
  const double d = 1000.0 / p;  // about 1 km east
  const Enu enu = frame.to_enu({kOregon.lat_deg, kOregon.lon_deg + d / kRadPerDeg, kOregon.height_m});
  EXPECT_NEAR(enu.east_m, p * std::sin(d), kRequirement_m / 100.0);
  EXPECT_NEAR(enu.north_m, p * std::sin(lat) * (1.0 - std::cos(d)), kRequirement_m / 100.0);
  EXPECT_NEAR(enu.up_m, -p * std::cos(lat) * (1.0 - std::cos(d)), kRequirement_m / 100.0);
}

TEST(EnuTest, PreservesDistancesToPointsWithinOneKilometre) {
  // ENU is a rigid motion of ECEF: its norm must equal the ECEF chord length.
  const LocalEnuFrame frame(kIowa);
  const Ecef origin = geodetic_to_ecef(kIowa);
  for (const Geodetic& point : {Geodetic{kIowa.lat_deg + 0.009, kIowa.lon_deg, kIowa.height_m},
                                Geodetic{kIowa.lat_deg, kIowa.lon_deg - 0.012, kIowa.height_m + 30.0},
                                Geodetic{kIowa.lat_deg - 0.006, kIowa.lon_deg + 0.008, kIowa.height_m - 5.0}}) {
    const Enu enu = frame.to_enu(point);
    EXPECT_NEAR(std::hypot(enu.east_m, enu.north_m, enu.up_m), distance_m(geodetic_to_ecef(point), origin), 1e-6);
  }
}

TEST(EnuTest, NorthIsNorth) {
  const LocalEnuFrame frame(kIowa);
  const Enu enu = frame.to_enu({kIowa.lat_deg + 0.009, kIowa.lon_deg, kIowa.height_m});
  EXPECT_NEAR(enu.east_m, 0.0, 1e-9);
  EXPECT_GT(enu.north_m, 999.0);
  EXPECT_LT(enu.north_m, 1001.0);
  EXPECT_LT(enu.up_m, 0.0);  // the Earth curves away below the tangent plane
}

TEST(EnuTest, RoundTripsWithinOneMillimetreOverOneKilometre) {
  std::mt19937_64 random(2014);
  std::uniform_real_distribution<double> offset_m(-1000.0, 1000.0);
  std::uniform_real_distribution<double> up_m(-50.0, 50.0);
  for (const Geodetic& origin : {kIowa, kOregon, Geodetic{-33.9, 151.2, 40.0}, Geodetic{78.2, 15.6, 10.0}}) {
    const LocalEnuFrame frame(origin);
    for (int i = 0; i < 2000; ++i) {
      const Enu enu{offset_m(random), offset_m(random), up_m(random)};
      const Geodetic geodetic = frame.to_geodetic(enu);
      const Enu back = frame.to_enu(geodetic);
      ASSERT_LT(std::hypot(back.east_m - enu.east_m, back.north_m - enu.north_m, back.up_m - enu.up_m), kRequirement_m);
      const Geodetic again = frame.to_geodetic(back);
      ASSERT_LT(distance_m(geodetic_to_ecef(again), geodetic_to_ecef(geodetic)), kRequirement_m);
    }
  }
}

}  // namespace
}  // namespace hitch::gps
