#pragma once
// A WGS-84 position: what the vehicle's GPS configuration and the HIL's emulated receivers
// agree on as the local frame's origin (the datum).
namespace hitch::contracts {

struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;  // above the ellipsoid: GGA's alt_msl_m + geoid_separation_m
};

}  // namespace hitch::contracts
