#include "supervisor/monitors/actuator_monitor.hpp"

#include <cmath>

namespace hitch::supervisor {
namespace {
constexpr std::array<const char*, kBodies> kAxle{"tractor_steering", "trailer_steering"};
}

void ActuatorMonitor::evaluate(const SupervisorInputs&, const MonitorContext& ctx, FaultReporter& out) noexcept {
  const std::array<double, kBodies> measured{ctx.filtered.tractor_steering_rad, ctx.filtered.trailer_steering_rad};
  const std::array<double, kBodies> command{ctx.applied.tractor_steering_rad, ctx.applied.trailer_steering_rad};
  for (std::size_t a = 0; a < axles_.size(); ++a) {
    Axle& axle = axles_[a];
    const double error_rad = measured[a] - command[a];
    const bool far = ctx.engaged() && !ctx.measurements_held && std::abs(error_rad) > config_.mismatch_rad;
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
