#include "hil/plant/sensors.hpp"

#include <cmath>

namespace hitch::hil {

double quantize(double value, double resolution) noexcept { return std::round(value / resolution) * resolution; }

GpsFix Sensors::gps(const PlantState& plant) noexcept {
  GpsFix fix;
  fix.tractor_x_m = plant.pose(0) + noise_.normal(config_.gps_sigma_m);
  fix.tractor_y_m = plant.pose(1) + noise_.normal(config_.gps_sigma_m);
  fix.trailer_x_m = plant.pose(3) + noise_.normal(config_.gps_sigma_m);
  fix.trailer_y_m = plant.pose(4) + noise_.normal(config_.gps_sigma_m);
  return fix;
}

AngleAndSpeedReading Sensors::angles_and_speed(const PlantState& plant) noexcept {
  const double r = config_.angle_resolution_rad;
  AngleAndSpeedReading out;
  out.delta_t_rad = quantize(plant.delta_t_rad + noise_.normal(config_.angle_sigma_rad), r);
  out.delta_i_rad = quantize(plant.delta_i_rad + noise_.normal(config_.angle_sigma_rad), r);
  out.hitch_angle_rad = quantize(plant.hitch_angle_rad() + noise_.normal(config_.angle_sigma_rad), r);
  out.speed_mps = plant.speed_mps + noise_.normal(config_.speed_sigma_mps);
  return out;
}

}  // namespace hitch::hil
