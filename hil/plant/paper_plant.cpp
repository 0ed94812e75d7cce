#include "hil/plant/paper_plant.hpp"

#include <algorithm>
#include <cmath>

#include "components/model/tractor_trailer_model.hpp"

namespace hitch::hil {
namespace {

// One lag-and-rate-limited actuator step towards the clamped target.
double follow(double actual, double target, double lag_s, double rate_per_s, double step_s) noexcept {
  const double lagged = actual + (1.0 - std::exp(-step_s / lag_s)) * (target - actual);
  const double max_change = rate_per_s * step_s;
  return actual + std::clamp(lagged - actual, -max_change, max_change);
}

}  // namespace

PaperPlant::PaperPlant(const PlantConfig& config, const PlantSpec& slips, const PlantState& initial)
    : config_(config), slips_(slips), state_(initial) {
  update_slips();
}

Eigen::Matrix<double, 6, 1> PaperPlant::flow(const Eigen::Matrix<double, 6, 1>& pose) const noexcept {
  const model::TractorTrailerModel model(config_.geometry);
  model::TractorTrailerModel::Input u(state_.delta_t_rad, state_.delta_i_rad);
  model::TractorTrailerModel::Parameters p;
  // beta from the state at every stage (header): the hitch angle is the yaw difference.
  p << state_.speed_mps, pose(2) - pose(5), state_.mu, state_.kappa, state_.eta;
  return model.flow(pose, u, p);
}

void PaperPlant::step(const ActuatorCommand& command) noexcept {
  const double h = config_.step_s;
  const double target_t =
      std::clamp(command.delta_t_rad, -config_.tractor_steering_stop_rad, config_.tractor_steering_stop_rad);
  const double target_i =
      std::clamp(command.delta_i_rad, -config_.trailer_steering_stop_rad, config_.trailer_steering_stop_rad);
  if (std::isfinite(target_t)) {
    state_.delta_t_rad = follow(state_.delta_t_rad, target_t, config_.steering_lag_s,
                                config_.steering_rate_rad_per_s, h);
  }
  if (std::isfinite(target_i)) {
    state_.delta_i_rad = follow(state_.delta_i_rad, target_i, config_.steering_lag_s,
                                config_.steering_rate_rad_per_s, h);
  }
  if (std::isfinite(command.speed_mps)) {
    state_.speed_mps = std::max(0.0, follow(state_.speed_mps, command.speed_mps, config_.speed_lag_s,
                                            config_.acceleration_limit_mps2, h));
  }

  const auto& x = state_.pose;
  const auto k1 = flow(x);
  const auto k2 = flow(x + 0.5 * h * k1);
  const auto k3 = flow(x + 0.5 * h * k2);
  const auto k4 = flow(x + h * k3);
  state_.pose = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  state_.odometer_m += state_.mu * state_.speed_mps * h;
  update_slips();
}

void PaperPlant::advance(const ActuatorCommand& command, double duration_s) noexcept {
  const auto steps = static_cast<long>(std::lround(duration_s / config_.step_s));
  for (long i = 0; i < steps; ++i) step(command);
}

void PaperPlant::update_slips() noexcept {
  state_.mu = slips_.mu;
  state_.kappa = slips_.kappa;
  state_.eta = slips_.eta;
  for (const auto& patch : slips_.slip_patches) {
    if (state_.odometer_m >= patch.from_m && state_.odometer_m < patch.to_m) {
      state_.mu = patch.mu.value_or(slips_.mu);
      state_.kappa = patch.kappa.value_or(slips_.kappa);
      state_.eta = patch.eta.value_or(slips_.eta);
    }
  }
}

}  // namespace hitch::hil
