#pragma once
// WGS-84 geodetic coordinates, Earth-centred Earth-fixed (ECEF) coordinates and a local
// east-north-up (ENU) frame at a configured origin. The ENU frame is the exact rotation of
// ECEF differences (no flat-Earth approximation), so it holds to well under 1 mm over 1 km.
#include "contracts/geodetic_point.hpp"

namespace hitch::gps {

// WGS-84 defining constants (NIMA TR8350.2).
inline constexpr double kWgs84SemiMajorAxis_m = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

using Geodetic = contracts::GeodeticPoint;

struct Ecef {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

struct Enu {
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
};

Ecef geodetic_to_ecef(const Geodetic& point) noexcept;
// Bowring's iteration (three steps reach double precision from the Earth's surface to orbit
// heights); the height uses the formula that stays accurate at the poles.
Geodetic ecef_to_geodetic(const Ecef& point) noexcept;

class LocalEnuFrame {
 public:
  explicit LocalEnuFrame(const Geodetic& origin) noexcept;

  Enu to_enu(const Geodetic& point) const noexcept;
  Geodetic to_geodetic(const Enu& point) const noexcept;
  Enu ecef_to_enu(const Ecef& point) const noexcept;
  Ecef enu_to_ecef(const Enu& point) const noexcept;
  const Geodetic& origin() const noexcept { return origin_; }

 private:
  Geodetic origin_;
  Ecef origin_ecef_;
  double sin_lat_, cos_lat_, sin_lon_, cos_lon_;
};

}  // namespace hitch::gps
