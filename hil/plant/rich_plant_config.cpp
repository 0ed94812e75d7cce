#include "hil/plant/rich_plant_config.hpp"

#include <cmath>

#include "hil/plant/drawbar_dynamics.hpp"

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

void read_dynamics(const PlantSpec& spec, RichPlantConfig& config) {
  const PlantDetail& d = spec.detail;
  config.model = spec.dynamic ? PlantModel::kDynamic : PlantModel::kKinematic;
  auto& y = config.dynamics;
  y.slope_deg = spec.slope_deg;
  y.grade_deg = spec.grade_deg;
  y.tractor_mass_kg = d.tractor_mass_kg.value_or(y.tractor_mass_kg);
  y.tractor_yaw_inertia_kg_m2 = d.tractor_yaw_inertia_kg_m2.value_or(y.tractor_yaw_inertia_kg_m2);
  y.tractor_cg_ahead_of_rear_axle_m = d.tractor_cg_ahead_of_rear_axle_m.value_or(y.tractor_cg_ahead_of_rear_axle_m);
  y.trailer_mass_kg = d.trailer_mass_kg.value_or(y.trailer_mass_kg);
  y.trailer_yaw_inertia_kg_m2 = d.trailer_yaw_inertia_kg_m2.value_or(y.trailer_yaw_inertia_kg_m2);
  y.trailer_cg_ahead_of_axle_m = d.trailer_cg_ahead_of_axle_m.value_or(y.trailer_cg_ahead_of_axle_m);
  y.trailer_rolling_resistance = d.trailer_rolling_resistance.value_or(y.trailer_rolling_resistance);
  y.front_cornering_stiffness_per_rad = d.front_cornering_stiffness_per_rad.value_or(y.front_cornering_stiffness_per_rad);
  y.rear_cornering_stiffness_per_rad = d.rear_cornering_stiffness_per_rad.value_or(y.rear_cornering_stiffness_per_rad);
  y.trailer_cornering_stiffness_per_rad =
      d.trailer_cornering_stiffness_per_rad.value_or(y.trailer_cornering_stiffness_per_rad);
  y.relaxation_length_m = d.relaxation_length_m.value_or(y.relaxation_length_m);
  y.friction = d.friction.value_or(y.friction);
  config.slip.friction = y.friction;
}

bool friction_ok(double value) noexcept { return positive(value) && value <= 2.0; }

const char* validate_dynamics(const RichPlantConfig& config) noexcept {
  const auto& y = config.dynamics;
  if (!positive(y.tractor_mass_kg) || !positive(y.trailer_mass_kg) || !positive(y.tractor_yaw_inertia_kg_m2) ||
      !positive(y.trailer_yaw_inertia_kg_m2)) {
    return "masses and yaw inertias must be positive";
  }
  if (!positive(y.front_cornering_stiffness_per_rad) || !positive(y.rear_cornering_stiffness_per_rad) ||
      !positive(y.trailer_cornering_stiffness_per_rad) || !positive(y.relaxation_length_m) ||
      !non_negative(y.low_speed_damping_s)) {
    return "cornering stiffnesses and the relaxation length must be positive";
  }
  if (!friction_ok(y.friction) || !friction_ok(config.slip.friction)) return "the friction coefficient must lie in (0, 2]";
  for (const auto& p : config.slip.patches) {
    if ((p.friction && !friction_ok(*p.friction)) || (p.stiffness_scale && !positive(*p.stiffness_scale))) {
      return "a slip patch's friction must lie in (0, 2] and its stiffness scale be positive";
    }
  }
  if (!non_negative(y.trailer_rolling_resistance) || !std::isfinite(y.slope_deg) || !std::isfinite(y.grade_deg) ||
      std::abs(y.slope_deg) > 30.0 || std::abs(y.grade_deg) > 30.0) {
    return "rolling resistance must be >= 0 and slopes within 30 deg";
  }
  const AxleLoads loads = static_axle_loads(config.geometry, y);
  if (!(loads.front_n > 0.0) || !(loads.rear_n > 0.0) || !(loads.trailer_n > 0.0)) {
    return "the centres of gravity leave an axle without load (tractor_cg_ahead_of_rear_axle_m, trailer_cg_ahead_of_axle_m)";
  }
  // Uphill the rear axle must pull both bodies up the grade and the trailer's rolling resistance.
  constexpr double kGravity = 9.81;
  const double grade = y.grade_deg * kDegToRad;
  const double needed_n = (y.tractor_mass_kg + y.trailer_mass_kg) * kGravity * std::sin(grade) +
                          y.trailer_rolling_resistance * loads.trailer_n * std::cos(grade);
  if (needed_n > y.friction * loads.rear_n * std::cos(grade)) {
    return "the tractor cannot pull the trailer up this grade: traction needed exceeds friction times the rear axle's load";
  }
  return "";
}

}  // namespace

const char* to_string(PlantModel model) noexcept { return model == PlantModel::kDynamic ? "dynamic" : "kinematic"; }

RichPlantConfig rich_plant_config_from(const PlantSpec& spec, std::uint64_t seed) {
  RichPlantConfig config;
  config.slip.mu = spec.mu;
  config.slip.kappa = spec.kappa;
  config.slip.eta = spec.eta;
  config.slip.patches = spec.slip_patches;
  config.antennas.gps_sigma_m = spec.gps_sigma_m;
  config.seed = seed;
  const PlantDetail& d = spec.detail;
  auto& g = config.geometry;
  g.rj1_behind_rear_axle_m = d.rj1_behind_rear_axle_m.value_or(g.rj1_behind_rear_axle_m);
  g.drawbar_m = d.drawbar_m.value_or(g.drawbar_m);
  g.rj2_to_trailer_axle_m = d.rj2_to_trailer_axle_m.value_or(g.rj2_to_trailer_axle_m);
  g.rear_track_m = d.rear_track_m.value_or(g.rear_track_m);
  for (HydraulicSteeringConfig* st : {&config.tractor_steering, &config.trailer_steering}) {
    st->lag_s = d.steering_lag_s.value_or(st->lag_s);
    st->dead_band_rad_per_s = d.steering_dead_band_rad_per_s.value_or(st->dead_band_rad_per_s);
  }
  if (d.tractor_rate_deg_s) config.tractor_steering.max_rate_rad_per_s = *d.tractor_rate_deg_s * kDegToRad;
  if (d.trailer_rate_deg_s) config.trailer_steering.max_rate_rad_per_s = *d.trailer_rate_deg_s * kDegToRad;
  auto& dr = config.drive;
  dr.speed_at_full_valve_mps = d.speed_at_full_valve_mps.value_or(dr.speed_at_full_valve_mps);
  dr.lag_s = d.drive_lag_s.value_or(dr.lag_s);
  dr.acceleration_limit_mps2 = d.acceleration_limit_mps2.value_or(dr.acceleration_limit_mps2);
  dr.brake_deceleration_mps2 = d.brake_deceleration_mps2.value_or(dr.brake_deceleration_mps2);
  auto& sl = config.slip;
  sl.ramp_m = d.slip_ramp_m.value_or(sl.ramp_m);
  sl.undulation_amplitude = d.undulation_amplitude.value_or(sl.undulation_amplitude);
  sl.undulation_wavelength_m = d.undulation_wavelength_m.value_or(sl.undulation_wavelength_m);
  sl.mu_loss_per_mps = d.mu_loss_per_mps.value_or(sl.mu_loss_per_mps);
  sl.side_slip_loss_per_mps = d.side_slip_loss_per_mps.value_or(sl.side_slip_loss_per_mps);
  auto& se = config.sensors;
  se.angle_noise_sigma_rad = d.angle_noise_sigma_rad.value_or(se.angle_noise_sigma_rad);
  if (d.angle_resolution_deg) se.angle_resolution_rad = *d.angle_resolution_deg * kDegToRad;
  se.wheel_radius_m = d.wheel_radius_m.value_or(se.wheel_radius_m);
  se.encoder_ticks_per_rev = d.encoder_ticks_per_rev.value_or(se.encoder_ticks_per_rev);
  read_dynamics(spec, config);
  config.antennas.latency_s = d.gps_latency_s.value_or(config.antennas.latency_s);
  config.antennas.rate_hz = d.gps_rate_hz.value_or(config.antennas.rate_hz);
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
  return validate_dynamics(config);
}

}  // namespace hitch::hil
