#pragma once
// The HIL's own WGS-84 conversion from its local east-north-up frame to latitude, longitude
// and ellipsoidal height, written apart from the vehicle's GPS driver (components/gps/enu.*)
// so that a bug in the driver's conversion shows up as a position error in the HIL instead of
// cancelling out. ECEF to geodetic is Heikkinen's closed form (no iteration; the driver
// iterates Bowring's), exact to well under a micrometre at the Earth's surface.
#include "contracts/geodetic_point.hpp"

namespace hitch::hil::pxi {

using contracts::GeodeticPoint;

class Wgs84Frame {
 public:
  explicit Wgs84Frame(const GeodeticPoint& origin) noexcept;

  GeodeticPoint to_geodetic(double east_m, double north_m, double up_m) const noexcept;
  const GeodeticPoint& origin() const noexcept { return origin_; }

 private:
  GeodeticPoint origin_;
  double origin_x_m_, origin_y_m_, origin_z_m_;
  double sin_lat_, cos_lat_, sin_lon_, cos_lon_;
};

}  // namespace hitch::hil::pxi
