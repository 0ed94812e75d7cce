#include "hil/pxi/wgs84_frame.hpp"

#include <cmath>
#include <numbers>

namespace hitch::hil::pxi {
namespace {

// WGS-84 (NIMA TR8350.2): semi-major axis and flattening; the rest derived.
constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
constexpr double kB = kA * (1.0 - kF);
constexpr double kE2 = kF * (2.0 - kF);              // first eccentricity squared
constexpr double kEp2 = kE2 / (1.0 - kE2);           // second eccentricity squared
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace

Wgs84Frame::Wgs84Frame(const GeodeticPoint& origin) noexcept : origin_(origin) {
  const double lat = origin.lat_deg * kRadPerDeg;
  const double lon = origin.lon_deg * kRadPerDeg;
  sin_lat_ = std::sin(lat);
  cos_lat_ = std::cos(lat);
  sin_lon_ = std::sin(lon);
  cos_lon_ = std::cos(lon);
  const double n = kA / std::sqrt(1.0 - kE2 * sin_lat_ * sin_lat_);  // prime vertical radius
  origin_x_m_ = (n + origin.height_m) * cos_lat_ * cos_lon_;
  origin_y_m_ = (n + origin.height_m) * cos_lat_ * sin_lon_;
  origin_z_m_ = (n * (1.0 - kE2) + origin.height_m) * sin_lat_;
}

GeodeticPoint Wgs84Frame::to_geodetic(double east_m, double north_m, double up_m) const noexcept {
  // The local axes in ECEF: east (-sin lon, cos lon, 0), north (-sin lat cos lon,
  // -sin lat sin lon, cos lat), up (cos lat cos lon, cos lat sin lon, sin lat).
  const double x = origin_x_m_ - sin_lon_ * east_m - sin_lat_ * cos_lon_ * north_m + cos_lat_ * cos_lon_ * up_m;
  const double y = origin_y_m_ + cos_lon_ * east_m - sin_lat_ * sin_lon_ * north_m + cos_lat_ * sin_lon_ * up_m;
  const double z = origin_z_m_ + cos_lat_ * north_m + sin_lat_ * up_m;

  // Heikkinen (1982), as in Zhu, "Conversion of Earth-centered Earth-fixed coordinates to
  // geodetic coordinates", IEEE TAES 30(3), 1994.
  const double p = std::hypot(x, y);
  const double big_f = 54.0 * kB * kB * z * z;
  const double g = p * p + (1.0 - kE2) * z * z - kE2 * (kA * kA - kB * kB);
  const double c = kE2 * kE2 * big_f * p * p / (g * g * g);
  const double s = std::cbrt(1.0 + c + std::sqrt(c * c + 2.0 * c));
  const double k = s + 1.0 + 1.0 / s;
  const double big_p = big_f / (3.0 * k * k * g * g);
  const double q = std::sqrt(1.0 + 2.0 * kE2 * kE2 * big_p);
  const double r0 = -(big_p * kE2 * p) / (1.0 + q) +
                    std::sqrt(0.5 * kA * kA * (1.0 + 1.0 / q) - big_p * (1.0 - kE2) * z * z / (q * (1.0 + q)) -
                              0.5 * big_p * p * p);
  const double t = p - kE2 * r0;
  const double u = std::sqrt(t * t + z * z);
  const double v = std::sqrt(t * t + (1.0 - kE2) * z * z);
  const double z0 = kB * kB * z / (kA * v);
  GeodeticPoint out;
  out.height_m = u * (1.0 - kB * kB / (kA * v));
  out.lat_deg = std::atan((z + kEp2 * z0) / p) / kRadPerDeg;
  out.lon_deg = std::atan2(y, x) / kRadPerDeg;
  return out;
}

}  // namespace hitch::hil::pxi
