#include "components/lowlevel/pid.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::lowlevel {

namespace {

bool non_negative(double value) noexcept { return std::isfinite(value) && value >= 0.0; }

}  // namespace

std::string validate(const PidConfig& c) {
  if (!non_negative(c.kp)) return "kp must be finite and >= 0";
  if (!non_negative(c.ki_per_s)) return "ki_per_s must be finite and >= 0";
  if (!non_negative(c.kd_s)) return "kd_s must be finite and >= 0";
  if (!non_negative(c.derivative_filter_s)) return "derivative_filter_s must be finite and >= 0";
  if (!std::isfinite(c.sample_time_s) || !(c.sample_time_s > 0.0)) return "sample_time_s must be finite and > 0";
  if (std::isnan(c.output_min) || std::isnan(c.output_max) || !(c.output_min <= c.output_max)) {
    return "output_min must be <= output_max";
  }
  if (!(c.output_rate_per_s > 0.0)) return "output_rate_per_s must be > 0";
  return {};
}

std::unique_ptr<Pid> Pid::create(const PidConfig& config, std::string& error) {
  error = validate(config);
  if (!error.empty()) return nullptr;
  return std::unique_ptr<Pid>(new Pid(config));
}

Pid::Pid(const PidConfig& config) : config_(config) { reset(0.0); }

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
