#include "supervisor/monitors/actuator_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::supervisor {
namespace {
constexpr std::array<const char*, kBodies> kAxle{"tractor_steering", "trailer_steering"};
constexpr double kNoiseRiseS = 0.5;
constexpr double kNoiseFallS = 0.5;
}

void ActuatorMonitor::track_noise(std::size_t a, double raw_rad, double dt_s) noexcept {
  Noise& n = noise_[a];
  if (!std::isfinite(raw_rad)) return;  // the input monitor's
  if (!n.seen) {
    n = Noise{raw_rad, true, 0.0};
    return;
  }
  const double change_rad = raw_rad - n.last_rad;
  n.last_rad = raw_rad;
  if (!(dt_s > 0.0)) return;
  const double sample_rad2 = 0.5 * change_rad * change_rad;
  const double time_constant_s = sample_rad2 > n.variance_rad2 ? kNoiseRiseS : kNoiseFallS;
  n.variance_rad2 += (sample_rad2 - n.variance_rad2) * dt_s / (time_constant_s + dt_s);
}

double ActuatorMonitor::noise_allowance_rad(Body axle) const noexcept {
  const double deviation_rad = std::sqrt(noise_[static_cast<std::size_t>(axle)].variance_rad2);
  return config_.noise_allowance * std::max(0.0, deviation_rad - config_.noise_floor_rad);
}

void ActuatorMonitor::node_reports(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out,
                                   std::array<bool, kBodies>& paused) noexcept {
  for (std::size_t a = 0; a < in.actuators.size(); ++a) {
    const ActuatorNodeInput& node = in.actuators[a];
    const bool watched = node.present && ctx.engaged() && ctx.mode != Mode::kStopped;
    const char* name = to_string(static_cast<ActuatorSlot>(a));
    // A node that says it cannot move: the actuator fault itself, once it persists past the
    // start-up states (off until the first enabled command arrives).
    const bool fault = watched && node.node_reports_fault;
    if (fault && !node_fault_[a]) node_fault_since_s_[a] = ctx.t_s;
    node_fault_[a] = fault;
    if (fault && ctx.t_s - node_fault_since_s_[a] >= config_.node_fault_s) {
      out.report(Fault::kActuatorMismatch, name, ctx.t_s - node_fault_since_s_[a], config_.node_fault_s);
    }
    if (!watched) continue;
    const bool steering = a < paused.size();
    // Holding while hitch is engaged: its commands do not reach it, and it brakes.
    if (node.holding && !node.node_reports_fault) {
      out.report(Fault::kActuatorHolding, name, 1.0, 0.0);
      if (steering) paused[a] = true;  // it holds on purpose: no evidence against the actuator
    }
    const double age_s = node.age_s == kNever ? ctx.t_s - ctx.start_s : node.age_s;
    if (!(age_s <= config_.feedback_max_age_s)) {
      out.report(Fault::kCanMessageLost, name, age_s, config_.feedback_max_age_s);
      if (steering) paused[a] = true;  // the reading is held, not measured
    }
  }
}

void ActuatorMonitor::response_test(std::size_t a, double measured_rad, double command_rad, bool fresh,
                                    const MonitorContext& ctx, FaultReporter& out) noexcept {
  Axle& axle = axles_[a];
  if (!std::isfinite(measured_rad) || !std::isfinite(command_rad)) return;  // the input monitor's
  if (!axle.running) {
    // Start from where the actuator is: the model then only has to follow the commands.
    axle = Axle{true, measured_rad, measured_rad, 0.0, 0.0};
    return;
  }
  const double dt_s = ctx.dt_s;
  const double rate_rad_per_s = config_.rate_rad_per_s[a];
  // STOPPED disables the nodes: they hold wherever they are, and so does the model.
  double expected_rate_rad_per_s = 0.0;
  if (ctx.mode != Mode::kStopped && dt_s > 0.0) {
    const double lagged = (command_rad - axle.expected_rad) * dt_s / (config_.response_lag_s + dt_s);
    const double step_rad = std::clamp(lagged, -rate_rad_per_s * dt_s, rate_rad_per_s * dt_s);
    axle.expected_rad += step_rad;
    expected_rate_rad_per_s = step_rad / dt_s;
  }
  if (dt_s > 0.0) {
    axle.lagged_rate_rad_per_s +=
        (expected_rate_rad_per_s - axle.lagged_rate_rad_per_s) * dt_s / (config_.rate_lag_s + dt_s);
  }
  axle.expected_filtered_rad += filter_s_ > 0.0
                                    ? (axle.expected_rad - axle.expected_filtered_rad) * dt_s / (filter_s_ + dt_s)
                                    : axle.expected_rad - axle.expected_filtered_rad;
  const double residual_rad = measured_rad - axle.expected_filtered_rad;
  if (!fresh) return;
  // While the actuator slews, its timing is the model's least certain part: a residual of the
  // rate times timing_s is explained too; while its rate changes (a start, a reversal), so is
  // the rate's lag behind the valve: the change not yet through that lag, times the lag.
  const double rate_change_rad_per_s = std::abs(expected_rate_rad_per_s - axle.lagged_rate_rad_per_s);
  const double allowance_rad = config_.allowance_rad + std::abs(expected_rate_rad_per_s) * config_.timing_s +
                               rate_change_rad_per_s * config_.rate_lag_s + noise_allowance_rad(static_cast<Body>(a));
  axle.sum_rad_s = std::max(0.0, axle.sum_rad_s + (std::abs(residual_rad) - allowance_rad) * dt_s);
  if (axle.sum_rad_s > config_.alarm_rad_s) {
    out.report(Fault::kActuatorMismatch, kAxle[a], residual_rad, config_.allowance_rad);
    out.report(Fault::kSensorStuck, kAxle[a], residual_rad, config_.allowance_rad);
  }
}

void ActuatorMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  std::array<bool, kBodies> paused{};
  node_reports(in, ctx, out, paused);
  const std::array<double, kBodies> measured{ctx.filtered.tractor_steering_rad, ctx.filtered.trailer_steering_rad};
  const std::array<double, kBodies> command{ctx.applied.tractor_steering_rad, ctx.applied.trailer_steering_rad};
  const std::array<double, kBodies> raw{in.measured.tractor_steering_rad, in.measured.trailer_steering_rad};
  for (std::size_t a = 0; a < noise_.size(); ++a) track_noise(a, raw[a], ctx.dt_s);
  const bool watching = ctx.engaged() && !ctx.measurements_held;
  for (std::size_t a = 0; a < axles_.size(); ++a) {
    if (!watching || paused[a]) {
      axles_[a].running = false;
      continue;
    }
    const ActuatorNodeInput& node = in.actuators[a];
    const bool fresh = ctx.measurement_age_s <= config_.fresh_age_s && (!node.present || node.age_s <= config_.fresh_age_s);
    response_test(a, measured[a], command[a], fresh, ctx, out);
  }
}

}  // namespace hitch::supervisor
