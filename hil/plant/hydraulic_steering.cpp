#include "hil/plant/hydraulic_steering.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::hil {

void HydraulicSteering::step(double reference_rad, double step_s) noexcept {
  if (stuck_) {
    rate_rad_per_s_ = 0.0;
    return;
  }
  const double target = std::isfinite(reference_rad) ? std::clamp(reference_rad, -config_.stop_rad, config_.stop_rad)
                                                     : angle_rad_;
  const double error = target - angle_rad_;
  const double proportional = config_.kp_per_s * error;
  const double unsaturated = proportional + integrator_rad_per_s_;
  // Anti-windup: integrate only while the valve is not saturated in the error's direction.
  if (std::abs(unsaturated) < config_.max_rate_rad_per_s || unsaturated * error < 0.0) {
    integrator_rad_per_s_ = std::clamp(integrator_rad_per_s_ + config_.ki_per_s2 * error * step_s,
                                       -config_.integrator_limit_rad_per_s, config_.integrator_limit_rad_per_s);
  }
  double valve = proportional + integrator_rad_per_s_;
  if (std::abs(valve) < config_.dead_band_rad_per_s) valve = 0.0;
  const double demanded = std::clamp(valve, -config_.max_rate_rad_per_s, config_.max_rate_rad_per_s);
  rate_rad_per_s_ += (1.0 - std::exp(-step_s / config_.lag_s)) * (demanded - rate_rad_per_s_);
  angle_rad_ += rate_rad_per_s_ * step_s;
  if (std::abs(angle_rad_) >= config_.stop_rad) {
    angle_rad_ = std::clamp(angle_rad_, -config_.stop_rad, config_.stop_rad);
    if (rate_rad_per_s_ * angle_rad_ > 0.0) rate_rad_per_s_ = 0.0;
  }
}

}  // namespace hitch::hil
