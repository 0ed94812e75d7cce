#include "components/lowlevel/speed_cascade.hpp"

#include <cmath>

namespace hitch::lowlevel {

std::unique_ptr<SpeedCascade> SpeedCascade::create(const SpeedCascadeConfig& config, std::string& error) {
  const auto speed = Pid::create(config.speed, error);
  if (!speed) {
    error = "speed cascade: speed." + error;
    return nullptr;
  }
  const auto pedal = Pid::create(config.pedal, error);
  if (!pedal) {
    error = "speed cascade: pedal." + error;
    return nullptr;
  }
  if (config.speed.sample_time_s != config.pedal.sample_time_s) {
    error = "speed cascade: speed.sample_time_s and pedal.sample_time_s must be equal (one sample time)";
    return nullptr;
  }
  return std::unique_ptr<SpeedCascade>(new SpeedCascade(*speed, *pedal));
}

void SpeedCascade::reset(double pedal_reference, double valve_voltage_v) noexcept {
  speed_.reset(pedal_reference);
  pedal_.reset(valve_voltage_v);
  inner_blocked_direction_ = 0;
}

SpeedCascadeOutput SpeedCascade::step(double speed_reference_mps, double speed_measured_mps,
                                      double pedal_measured) noexcept {
  if (!std::isfinite(speed_reference_mps) || !std::isfinite(speed_measured_mps) || !std::isfinite(pedal_measured)) {
    return {speed_.output(), pedal_.output(), LoopStatus::kNonFiniteInput, LoopStatus::kNonFiniteInput};
  }
  const LoopOutput pedal_reference = speed_.step(speed_reference_mps, speed_measured_mps, inner_blocked_direction_);
  const LoopOutput voltage = pedal_.step(pedal_reference.value, pedal_measured);
  // A clamped voltage blocks more pedal in the direction the inner error pushes.
  const double inner_error = pedal_reference.value - pedal_measured;
  inner_blocked_direction_ = 0;
  if (voltage.status == LoopStatus::kSaturated || voltage.status == LoopStatus::kRateLimited) {
    inner_blocked_direction_ = inner_error > 0.0 ? 1 : (inner_error < 0.0 ? -1 : 0);
  }
  return {pedal_reference.value, voltage.value, pedal_reference.status, voltage.status};
}

}  // namespace hitch::lowlevel
