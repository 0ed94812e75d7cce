#include "components/lowlevel/steering_loop.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::lowlevel {

std::unique_ptr<SteeringLoop> SteeringLoop::create(const SteeringLoopConfig& config, std::string& error) {
  if (!std::isfinite(config.steering_min_rad) || !std::isfinite(config.steering_max_rad) ||
      !(config.steering_min_rad < config.steering_max_rad)) {
    error = "steering loop: steering_min_rad and steering_max_rad must be finite with min < max";
    return nullptr;
  }
  if (config.pi.kd_s != 0.0) {
    error = "steering loop: pi.kd_s must be 0 (a PI loop)";
    return nullptr;
  }
  const auto pi = Pid::create(config.pi, error);
  if (!pi) {
    error = "steering loop: pi." + error;
    return nullptr;
  }
  return std::unique_ptr<SteeringLoop>(new SteeringLoop(config, *pi));
}

SteeringLoop::SteeringLoop(const SteeringLoopConfig& config, const Pid& pi)
    : steering_min_rad_(config.steering_min_rad), steering_max_rad_(config.steering_max_rad), pi_(pi) {}

SteeringOutput SteeringLoop::step(double reference_rad, double measured_rad) noexcept {
  if (!std::isfinite(reference_rad)) {
    return {pi_.output(), LoopStatus::kNonFiniteInput, false};
  }
  const double bounded_rad = std::clamp(reference_rad, steering_min_rad_, steering_max_rad_);
  const LoopOutput out = pi_.step(bounded_rad, measured_rad);
  return {out.value, out.status, bounded_rad != reference_rad};
}

}  // namespace hitch::lowlevel
