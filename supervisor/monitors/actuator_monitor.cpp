#include "supervisor/monitors/actuator_monitor.hpp"

#include <cmath>

namespace hitch::supervisor {
namespace {
constexpr std::array<const char*, kBodies> kAxle{"tractor_steering", "trailer_steering"};
}

bool ActuatorMonitor::node_reports(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out,
                                   std::array<bool, kBodies>& feedback_lost) noexcept {
  feedback_lost.fill(false);
  if (!ctx.engaged()) return false;
  bool any = false;
  for (std::size_t a = 0; a < in.actuators.size(); ++a) {
    const ActuatorNodeInput& node = in.actuators[a];
    if (!node.present) continue;
    const char* name = to_string(static_cast<ActuatorSlot>(a));
    const bool steering = a < kAxle.size();
    // The ECU says it cannot move: the actuator fault itself, no need to wait for the response.
    if (node.node_reports_fault) {
      out.report(Fault::kActuatorMismatch, name, 1.0, 0.0);
      any = true;
    }
    // Holding means it has had no command for 200 ms while hitch is engaged: hitch's commands
    // do not reach it, and it brakes.
    if (node.holding && !node.node_reports_fault) out.report(Fault::kActuatorHolding, name, 1.0, 0.0);
    const double age_s = node.age_s == kNever ? ctx.t_s - ctx.start_s : node.age_s;
    if (!(age_s <= config_.feedback_max_age_s)) {
      out.report(Fault::kCanMessageLost, name, age_s, config_.feedback_max_age_s);
      if (steering) feedback_lost[a] = true;
    }
  }
  return any;
}

void ActuatorMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  std::array<bool, kBodies> feedback_lost{};
  node_reports(in, ctx, out, feedback_lost);
  const std::array<double, kBodies> measured{ctx.filtered.tractor_steering_rad, ctx.filtered.trailer_steering_rad};
  const std::array<double, kBodies> command{ctx.applied.tractor_steering_rad, ctx.applied.trailer_steering_rad};
  for (std::size_t a = 0; a < axles_.size(); ++a) {
    Axle& axle = axles_[a];
    const double error_rad = measured[a] - command[a];
    const bool far = ctx.engaged() && !ctx.measurements_held && !feedback_lost[a] &&
                     std::abs(error_rad) > config_.mismatch_rad;
    if (!far) {
      axle.holding = false;
      continue;
    }
    if (!axle.holding || std::abs(measured[a] - axle.reference_rad) >= config_.progress_rad) {
      axle.holding = true;
      axle.since_s = ctx.t_s;
      axle.reference_rad = measured[a];
    }
    if (ctx.t_s - axle.since_s >= config_.mismatch_s) {
      out.report(Fault::kActuatorMismatch, kAxle[a], error_rad, config_.mismatch_rad);
      out.report(Fault::kSensorStuck, kAxle[a], measured[a], config_.progress_rad);
    }
  }
}

}  // namespace hitch::supervisor
