#include "components/lowlevel/pid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hitch::lowlevel {

Pid::Pid(const PidConfig& config, double initial_output) : config_(config) {
  const bool gains_ok = std::isfinite(config.kp) && config.kp >= 0.0 && std::isfinite(config.ki_per_s) &&
                        config.ki_per_s >= 0.0 && std::isfinite(config.kd_s) && config.kd_s >= 0.0 &&
                        std::isfinite(config.derivative_filter_s) && config.derivative_filter_s >= 0.0;
  const bool timing_ok = std::isfinite(config.sample_time_s) && config.sample_time_s > 0.0;
  const bool limits_ok = !std::isnan(config.output_min) && !std::isnan(config.output_max) &&
                         config.output_min <= config.output_max && config.output_rate_per_s > 0.0;
  if (!gains_ok || !timing_ok || !limits_ok) {
    throw std::invalid_argument(
        "pid: gains and derivative filter must be finite and >= 0, sample_time_s > 0, "
        "output_min <= output_max, output_rate_per_s > 0");
  }
  reset(initial_output);
}

void Pid::reset(double output) noexcept {
  output_ = std::isfinite(output) ? std::clamp(output, config_.output_min, config_.output_max) : 0.0;
  integral_ = output_;
  derivative_ = 0.0;
  have_measurement_ = false;
}

LoopOutput Pid::step(double setpoint, double measurement, int blocked_direction) noexcept {
  if (!std::isfinite(setpoint) || !std::isfinite(measurement)) {
    return {output_, LoopStatus::kNonFiniteInput};
  }
  const double dt = config_.sample_time_s;
  const double error = setpoint - measurement;

  double derivative = 0.0;
  if (have_measurement_ && config_.kd_s > 0.0) {
    const double a = config_.derivative_filter_s / (config_.derivative_filter_s + dt);
    derivative = a * derivative_ - config_.kd_s * (1.0 - a) * (measurement - last_measurement_) / dt;
  }

  const double candidate_integral = integral_ + config_.ki_per_s * dt * error;
  const double max_step = config_.output_rate_per_s * dt;
  const double upper = std::min(config_.output_max, output_ + max_step);
  const double lower = std::max(config_.output_min, output_ - max_step);
  // Conditional integration: the integral moves towards its new value only as far as the
  // clamp on the side the error pushes towards leaves room (never backwards), and not at all in
  // a direction the cascade blocks.
  const double proportional = config_.kp * error;
  double integral = candidate_integral;
  if (error > 0.0 && (blocked_direction > 0 || proportional + candidate_integral + derivative > upper)) {
    integral = blocked_direction > 0 ? integral_ : std::max(integral_, upper - proportional - derivative);
  } else if (error < 0.0 && (blocked_direction < 0 || proportional + candidate_integral + derivative < lower)) {
    integral = blocked_direction < 0 ? integral_ : std::min(integral_, lower - proportional - derivative);
  }
  const double raw = proportional + integral + derivative;

  LoopStatus status = LoopStatus::kOk;
  double value = std::clamp(raw, config_.output_min, config_.output_max);
  if (value != raw) {
    status = LoopStatus::kSaturated;
  }
  const double limited = std::clamp(value, output_ - max_step, output_ + max_step);
  if (limited != value) {
    status = LoopStatus::kRateLimited;
    value = limited;
  }

  integral_ = integral;
  derivative_ = derivative;
  last_measurement_ = measurement;
  have_measurement_ = true;
  output_ = value;
  return {value, status};
}

}  // namespace hitch::lowlevel
