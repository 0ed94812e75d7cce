#include "hil/plant/tractor_trailer_plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace hitch::hil {
namespace {

// (x_t, y_t, theta, beta): the integrated state; the steering angles, the trailer steering
// rate, the wheel speed and the slips are held over one step.
using Kinematic = std::array<double, 4>;

struct HeldInputs {
  double ground_speed_mps;  // mu v
  double delta_t_rad;
  double delta_i_rad;
  double delta_i_rate_rad_per_s;
  PlantSlips slips;
};

Kinematic flow(const Kinematic& y, const HeldInputs& u, const DrawbarGeometry& g) noexcept {
  const double theta = y[2];
  const double beta = y[3];
  const double v = u.ground_speed_mps;
  const double theta_dot = v * std::tan(u.slips.kappa * u.delta_t_rad) / g.tractor_wheelbase_m;
  // RJ1's velocity: the rear axle's plus the yaw rate times the lever behind it.
  const double a = g.rj1_behind_rear_axle_m;
  const double v1x = v * std::cos(theta) + a * theta_dot * std::sin(theta);
  const double v1y = v * std::sin(theta) - a * theta_dot * std::cos(theta);
  const double phi = theta - beta;        // drawbar heading
  const double psi = phi + u.delta_i_rad;  // trailer heading
  // Trailer side slip: the axle skids so that only eta of the trailer steering takes effect,
  // i.e. the axle moves along psi - (1 - eta) delta_i instead of psi.
  const double skid = -(1.0 - u.slips.eta) * u.delta_i_rad;
  const double track = psi + skid;
  // No lateral velocity of the axle across its track; with psi' = phi' + delta_i' that
  // constraint is linear in phi'.
  const double lever_l = g.rj2_to_trailer_axle_m;
  const double lateral_v1 = -v1x * std::sin(track) + v1y * std::cos(track);
  const double phi_dot = (lateral_v1 - lever_l * u.delta_i_rate_rad_per_s * std::cos(skid)) /
                         (g.drawbar_m * std::cos(u.delta_i_rad + skid) + lever_l * std::cos(skid));
  return {v * std::cos(theta), v * std::sin(theta), theta_dot, theta_dot - phi_dot};
}

Kinematic add_scaled(const Kinematic& y, const Kinematic& k, double h) noexcept {
  return {y[0] + h * k[0], y[1] + h * k[1], y[2] + h * k[2], y[3] + h * k[3]};
}

}  // namespace

TractorTrailerPlant::TractorTrailerPlant(const RichPlantConfig& config, double x_t_m, double y_t_m,
                                         double theta_rad) noexcept
    : config_(config),
      tractor_steering_(config.tractor_steering),
      trailer_steering_(config.trailer_steering),
      dynamics_(config.geometry, config.dynamics, theta_rad),
      tick_length_m_(2.0 * std::numbers::pi * config.sensors.wheel_radius_m / config.sensors.encoder_ticks_per_rev) {
  state_.x_t_m = x_t_m;
  state_.y_t_m = y_t_m;
  state_.theta_rad = theta_rad;
  state_.slips = slips_at(config_.slip, 0.0, 0.0);
  dynamic_.q = {x_t_m, y_t_m, theta_rad, 0.0};
}

void TractorTrailerPlant::set_actuator_stuck(bool tractor, bool stuck) noexcept {
  (tractor ? tractor_steering_ : trailer_steering_).set_stuck(stuck);
}

void TractorTrailerPlant::advance(const PlantInputs& inputs, double duration_s) noexcept {
  const auto steps = static_cast<long>(std::lround(duration_s / config_.step_s));
  for (long i = 0; i < steps; ++i) step(inputs);
}

void TractorTrailerPlant::step_drive(const PlantInputs& inputs, double h) noexcept {
  const auto& d = config_.drive;
  double& v = state_.wheel_speed_mps;
  state_.braking = inputs.brake || !std::isfinite(inputs.valve_percent);
  if (state_.braking) {
    const double change = d.brake_deceleration_mps2 * h;
    v = std::abs(v) <= change ? 0.0 : v - std::copysign(change, v);
    return;
  }
  const double valve = std::clamp(inputs.valve_percent, -100.0, 100.0);
  const double target = std::abs(valve) < d.valve_dead_band_percent ? 0.0 : valve / 100.0 * d.speed_at_full_valve_mps;
  const double lagged = (1.0 - std::exp(-h / d.lag_s)) * (target - v);
  const double max_change = d.acceleration_limit_mps2 * h;
  v += std::clamp(lagged, -max_change, max_change);
}

void TractorTrailerPlant::step(const PlantInputs& inputs) noexcept {
  const double h = config_.step_s;
  tractor_steering_.step(inputs.tractor_steer_ref_rad, h);
  trailer_steering_.step(inputs.trailer_steer_ref_rad, h);
  step_drive(inputs, h);
  state_.delta_t_rad = tractor_steering_.angle_rad();
  state_.delta_t_rate_rad_per_s = tractor_steering_.rate_rad_per_s();
  state_.delta_i_rad = trailer_steering_.angle_rad();
  state_.slips = slips_at(config_.slip, state_.odometer_m, state_.wheel_speed_mps);

  const double ground_speed_mps = state_.slips.mu * state_.wheel_speed_mps;
  const double trailer_rate_before = state_.delta_i_rate_rad_per_s;
  state_.delta_i_rate_rad_per_s = trailer_steering_.rate_rad_per_s();
  if (config_.model == PlantModel::kDynamic) {
    step_dynamic(h, (state_.delta_i_rate_rad_per_s - trailer_rate_before) / h);
  } else {
    step_kinematic(h);
  }
  const auto& g = config_.geometry;

  // The rear wheels roll at the wheel speed, each on its side of the turn: the bicycle's
  // curvature (paper's kappa), or the dynamic plant's yaw rate over its speed.
  const double curvature = config_.model == PlantModel::kDynamic && std::abs(ground_speed_mps) > 1e-3
                               ? dynamic_.q_dot[2] / ground_speed_mps
                               : std::tan(state_.slips.kappa * state_.delta_t_rad) / g.tractor_wheelbase_m;
  const double half_track = 0.5 * g.rear_track_m;
  state_.left_wheel_m += state_.wheel_speed_mps * (1.0 - half_track * curvature) * h;
  state_.right_wheel_m += state_.wheel_speed_mps * (1.0 + half_track * curvature) * h;
  state_.odometer_m += ground_speed_mps * h;
  state_.t_s += h;
}

void TractorTrailerPlant::step_kinematic(double h) noexcept {
  const HeldInputs u{state_.slips.mu * state_.wheel_speed_mps, state_.delta_t_rad, state_.delta_i_rad,
                     state_.delta_i_rate_rad_per_s, state_.slips};
  const Kinematic y{state_.x_t_m, state_.y_t_m, state_.theta_rad, state_.beta_rad};
  const Kinematic k1 = flow(y, u, config_.geometry);
  const Kinematic k2 = flow(add_scaled(y, k1, 0.5 * h), u, config_.geometry);
  const Kinematic k3 = flow(add_scaled(y, k2, 0.5 * h), u, config_.geometry);
  const Kinematic k4 = flow(add_scaled(y, k3, h), u, config_.geometry);
  Kinematic next = y;
  for (std::size_t i = 0; i < next.size(); ++i) next[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  state_.x_t_m = next[0];
  state_.y_t_m = next[1];
  state_.theta_rad = next[2];
  state_.beta_rad = next[3];
}

DynamicInputs TractorTrailerPlant::dynamic_inputs(double delta_i_acceleration_rad_per_s2) const noexcept {
  DynamicInputs u;
  u.ground_speed_mps = state_.slips.mu * state_.wheel_speed_mps;
  u.delta_t_rad = state_.delta_t_rad;
  u.delta_i_rad = state_.delta_i_rad;
  u.delta_i_rate_rad_per_s = state_.delta_i_rate_rad_per_s;
  u.delta_i_acceleration_rad_per_s2 = delta_i_acceleration_rad_per_s2;
  u.slips = state_.slips;
  return u;
}

void TractorTrailerPlant::step_dynamic(double h, double delta_i_acceleration_rad_per_s2) noexcept {
  dynamics_.step(dynamic_, dynamic_inputs(delta_i_acceleration_rad_per_s2), h);
  state_.x_t_m = dynamic_.q[0];
  state_.y_t_m = dynamic_.q[1];
  state_.theta_rad = dynamic_.q[2];
  state_.beta_rad = dynamic_.q[3];
}

DynamicForces TractorTrailerPlant::dynamic_forces() const noexcept {
  if (config_.model != PlantModel::kDynamic) return {};
  return dynamics_.forces(dynamic_, dynamic_inputs(0.0));
}

PlantPoint TractorTrailerPlant::rj1() const noexcept {
  const double a = config_.geometry.rj1_behind_rear_axle_m;
  return {state_.x_t_m - a * std::cos(state_.theta_rad), state_.y_t_m - a * std::sin(state_.theta_rad)};
}

PlantPoint TractorTrailerPlant::rj2() const noexcept {
  const PlantPoint p = rj1();
  const double phi = drawbar_heading_rad();
  const double d = config_.geometry.drawbar_m;
  return {p.x_m - d * std::cos(phi), p.y_m - d * std::sin(phi)};
}

PlantPoint TractorTrailerPlant::trailer_axle() const noexcept {
  const PlantPoint p = rj2();
  const double psi = trailer_heading_rad();
  const double l = config_.geometry.rj2_to_trailer_axle_m;
  return {p.x_m - l * std::cos(psi), p.y_m - l * std::sin(psi)};
}

PlantPoint TractorTrailerPlant::trailer_antenna() const noexcept {
  const PlantPoint p = trailer_axle();
  const double psi = trailer_heading_rad();
  const double ahead = config_.geometry.trailer_antenna_ahead_of_axle_m;
  return {p.x_m + ahead * std::cos(psi), p.y_m + ahead * std::sin(psi)};
}

std::int64_t TractorTrailerPlant::left_encoder_ticks() const noexcept {
  return static_cast<std::int64_t>(std::floor(state_.left_wheel_m / tick_length_m_));
}

std::int64_t TractorTrailerPlant::right_encoder_ticks() const noexcept {
  return static_cast<std::int64_t>(std::floor(state_.right_wheel_m / tick_length_m_));
}

PlantState TractorTrailerPlant::paper_view() const noexcept {
  PlantState view;
  const PlantPoint trailer = trailer_antenna();
  view.pose << state_.x_t_m, state_.y_t_m, state_.theta_rad, trailer.x_m, trailer.y_m, trailer_heading_rad();
  view.speed_mps = state_.wheel_speed_mps;
  view.delta_t_rad = state_.delta_t_rad;
  view.delta_i_rad = state_.delta_i_rad;
  view.odometer_m = state_.odometer_m;
  view.mu = state_.slips.mu;
  view.kappa = state_.slips.kappa;
  view.eta = state_.slips.eta;
  if (config_.model == PlantModel::kDynamic) view.drawbar_lateral_n = dynamic_forces().drawbar_lateral_n;
  return view;
}

}  // namespace hitch::hil
