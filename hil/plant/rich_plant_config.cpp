#include "hil/plant/rich_plant_config.hpp"

#include <cmath>

namespace hitch::hil {
namespace {

bool positive(double value) noexcept { return std::isfinite(value) && value > 0.0; }
bool non_negative(double value) noexcept { return std::isfinite(value) && value >= 0.0; }
bool slip_ok(double value) noexcept { return std::isfinite(value) && value >= 0.25 && value <= 1.0; }

const char* validate_steering(const HydraulicSteeringConfig& c) noexcept {
  if (!positive(c.kp_per_s) || !non_negative(c.ki_per_s2)) return "steering PI gains must be kp > 0, ki >= 0";
  if (!non_negative(c.dead_band_rad_per_s) || !non_negative(c.integrator_limit_rad_per_s)) {
    return "steering dead band and integrator limit must be >= 0";
  }
  if (!positive(c.max_rate_rad_per_s) || !positive(c.lag_s) || !positive(c.stop_rad)) {
    return "steering rate limit, lag and stop must be positive";
  }
  return "";
}

}  // namespace

RichPlantConfig rich_plant_config_from(const PlantSpec& spec, std::uint64_t seed) {
  RichPlantConfig config;
  config.slip.mu = spec.mu;
  config.slip.kappa = spec.kappa;
  config.slip.eta = spec.eta;
  config.slip.patches = spec.slip_patches;
  config.antennas.gps_sigma_m = spec.gps_sigma_m;
  config.seed = seed;
  return config;
}

const char* validate(const RichPlantConfig& config) noexcept {
  const auto& g = config.geometry;
  if (!positive(config.step_s)) return "step_s must be positive";
  if (!positive(g.tractor_wheelbase_m) || !positive(g.rj1_behind_rear_axle_m) || !positive(g.drawbar_m) ||
      !positive(g.rj2_to_trailer_axle_m) || !positive(g.rear_track_m) || !std::isfinite(g.trailer_antenna_ahead_of_axle_m)) {
    return "geometry lengths must be positive";
  }
  if (const char* e = validate_steering(config.tractor_steering); *e != '\0') return e;
  if (const char* e = validate_steering(config.trailer_steering); *e != '\0') return e;
  const auto& d = config.drive;
  if (!positive(d.speed_at_full_valve_mps) || !non_negative(d.valve_dead_band_percent) || !positive(d.lag_s) ||
      !positive(d.acceleration_limit_mps2) || !positive(d.brake_deceleration_mps2)) {
    return "drive speed, lag, acceleration and brake must be positive";
  }
  const auto& s = config.slip;
  if (!slip_ok(s.mu) || !slip_ok(s.kappa) || !slip_ok(s.eta)) return "slips must lie in [0.25, 1]";
  for (const auto& p : s.patches) {
    if (!(p.to_m > p.from_m)) return "a slip patch must end after it starts";
    if ((p.mu && !slip_ok(*p.mu)) || (p.kappa && !slip_ok(*p.kappa)) || (p.eta && !slip_ok(*p.eta))) {
      return "slips must lie in [0.25, 1]";
    }
  }
  if (!non_negative(s.ramp_m) || !non_negative(s.undulation_amplitude) || !positive(s.undulation_wavelength_m) ||
      !non_negative(s.mu_loss_per_mps) || !non_negative(s.side_slip_loss_per_mps)) {
    return "slip ramp, undulation and speed losses must be >= 0 (wavelength > 0)";
  }
  const auto& n = config.sensors;
  if (!positive(n.angle_resolution_rad) || !non_negative(n.angle_noise_sigma_rad) || !positive(n.wheel_radius_m) ||
      n.encoder_ticks_per_rev == 0) {
    return "sensor resolution, wheel radius and ticks per revolution must be positive";
  }
  const auto& a = config.antennas;
  if (!non_negative(a.gps_sigma_m) || !non_negative(a.latency_s) || !positive(a.rate_hz)) {
    return "GPS sigma and latency must be >= 0, rate > 0";
  }
  return "";
}

}  // namespace hitch::hil
