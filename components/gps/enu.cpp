#include "components/gps/enu.hpp"

#include <cmath>
#include <numbers>

namespace hitch::gps {
namespace {

constexpr double kA = kWgs84SemiMajorAxis_m;
constexpr double kF = kWgs84Flattening;
constexpr double kB = kA * (1.0 - kF);                  // semi-minor axis
constexpr double kE2 = kF * (2.0 - kF);                 // first eccentricity squared
constexpr double kEp2 = kE2 / ((1.0 - kF) * (1.0 - kF));  // second eccentricity squared
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

double prime_vertical_radius_m(double sin_lat) noexcept { return kA / std::sqrt(1.0 - kE2 * sin_lat * sin_lat); }

}  // namespace

Ecef geodetic_to_ecef(const Geodetic& point) noexcept {
  const double lat = point.lat_deg * kRadPerDeg;
  const double lon = point.lon_deg * kRadPerDeg;
  const double sin_lat = std::sin(lat);
  const double cos_lat = std::cos(lat);
  const double n = prime_vertical_radius_m(sin_lat);
  return Ecef{(n + point.height_m) * cos_lat * std::cos(lon), (n + point.height_m) * cos_lat * std::sin(lon),
              (n * (1.0 - kE2) + point.height_m) * sin_lat};
}

Geodetic ecef_to_geodetic(const Ecef& point) noexcept {
  const double p = std::hypot(point.x_m, point.y_m);
  const double lon = std::atan2(point.y_m, point.x_m);
  // Bowring (1976): iterate on the parametric latitude beta.
  double beta = std::atan2(point.z_m, (1.0 - kF) * p);
  double lat = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double sin_beta = std::sin(beta);
    const double cos_beta = std::cos(beta);
    lat = std::atan2(point.z_m + kEp2 * kB * sin_beta * sin_beta * sin_beta,
                     p - kE2 * kA * cos_beta * cos_beta * cos_beta);
    beta = std::atan2((1.0 - kF) * std::sin(lat), std::cos(lat));
  }
  const double sin_lat = std::sin(lat);
  const double cos_lat = std::cos(lat);
  const double height = p * cos_lat + point.z_m * sin_lat - kA * std::sqrt(1.0 - kE2 * sin_lat * sin_lat);
  return Geodetic{lat / kRadPerDeg, lon / kRadPerDeg, height};
}

LocalEnuFrame::LocalEnuFrame(const Geodetic& origin) noexcept
    : origin_(origin),
      origin_ecef_(geodetic_to_ecef(origin)),
      sin_lat_(std::sin(origin.lat_deg * kRadPerDeg)),
      cos_lat_(std::cos(origin.lat_deg * kRadPerDeg)),
      sin_lon_(std::sin(origin.lon_deg * kRadPerDeg)),
      cos_lon_(std::cos(origin.lon_deg * kRadPerDeg)) {}

Enu LocalEnuFrame::ecef_to_enu(const Ecef& point) const noexcept {
  const double dx = point.x_m - origin_ecef_.x_m;
  const double dy = point.y_m - origin_ecef_.y_m;
  const double dz = point.z_m - origin_ecef_.z_m;
  return Enu{-sin_lon_ * dx + cos_lon_ * dy,
             -sin_lat_ * cos_lon_ * dx - sin_lat_ * sin_lon_ * dy + cos_lat_ * dz,
             cos_lat_ * cos_lon_ * dx + cos_lat_ * sin_lon_ * dy + sin_lat_ * dz};
}

Ecef LocalEnuFrame::enu_to_ecef(const Enu& point) const noexcept {
  // The transpose of the rotation in ecef_to_enu.
  return Ecef{origin_ecef_.x_m - sin_lon_ * point.east_m - sin_lat_ * cos_lon_ * point.north_m + cos_lat_ * cos_lon_ * point.up_m,
              origin_ecef_.y_m + cos_lon_ * point.east_m - sin_lat_ * sin_lon_ * point.north_m + cos_lat_ * sin_lon_ * point.up_m,
              origin_ecef_.z_m + cos_lat_ * point.north_m + sin_lat_ * point.up_m};
}

Enu LocalEnuFrame::to_enu(const Geodetic& point) const noexcept { return ecef_to_enu(geodetic_to_ecef(point)); }

Geodetic LocalEnuFrame::to_geodetic(const Enu& point) const noexcept { return ecef_to_geodetic(enu_to_ecef(point)); }

}  // namespace hitch::gps
