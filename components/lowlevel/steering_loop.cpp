#include "components/lowlevel/steering_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hitch::lowlevel {
namespace {

const PidConfig& checked_pi(const SteeringLoopConfig& config) {
  if (config.pi.kd_s != 0.0) {
    throw std::invalid_argument("steering loop: a PI loop, kd_s must be 0");
  }
  if (!std::isfinite(config.steering_min_rad) || !std::isfinite(config.steering_max_rad) ||
      config.steering_min_rad >= config.steering_max_rad) {
    throw std::invalid_argument("steering loop: steering bounds must be finite with min < max");
  }
  return config.pi;
}

}  // namespace

SteeringLoop::SteeringLoop(const SteeringLoopConfig& config)
    : steering_min_rad_(config.steering_min_rad),
      steering_max_rad_(config.steering_max_rad),
      pi_(checked_pi(config)) {}

SteeringOutput SteeringLoop::step(double reference_rad, double measured_rad) noexcept {
  if (!std::isfinite(reference_rad)) {
    return {pi_.output(), LoopStatus::kNonFiniteInput, false};
  }
  const double bounded_rad = std::clamp(reference_rad, steering_min_rad_, steering_max_rad_);
  const LoopOutput out = pi_.step(bounded_rad, measured_rad);
  return {out.value, out.status, bounded_rad != reference_rad};
}

}  // namespace hitch::lowlevel
