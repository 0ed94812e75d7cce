#include "supervisor/monitors/constraint_monitor.hpp"

#include <cmath>

namespace hitch::supervisor {
namespace {
constexpr std::array<const char*, kBodies> kCommandAxle{"tractor_steering", "trailer_steering"};
constexpr std::array<const char*, kBodies> kBody{"tractor", "trailer"};
}  // namespace

void ConstraintMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  if (!ctx.engaged()) {
    overspeed_.reset();
    return;
  }
  if (is_tracking(ctx.mode)) {
    const std::array<double, kBodies> cmd{in.commands.tractor_steering_rad, in.commands.trailer_steering_rad};
    for (std::size_t a = 0; a < cmd.size(); ++a) {
      // A non-finite command is out of bounds too (and the input monitor's NaN).
      if (!(std::abs(cmd[a]) <= config_.steering_bound_rad[a])) {
        out.report(Fault::kCommandOutOfBounds, kCommandAxle[a], cmd[a], config_.steering_bound_rad[a]);
      }
    }
  }
  const double beta = ctx.filtered.hitch_angle_rad;
  if (std::abs(beta) > config_.jackknife_limit_rad) {
    out.report(Fault::kJackknife, "hitch_angle", beta, config_.jackknife_limit_rad);
  }
  const double limit = ctx.speed_limit_mps + config_.overspeed_margin_mps;
  const double speed = std::abs(ctx.speed_in_use_mps);
  if (overspeed_.update(speed > limit, ctx.t_s, config_.overspeed_s)) {
    out.report(Fault::kOverspeed, "speed", speed, limit);
  }
}

void TrackingMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) const noexcept {
  if (!is_tracking(ctx.mode)) return;
  for (std::size_t b = 0; b < in.tracking_error_m.size(); ++b) {
    const double error_m = in.tracking_error_m[b];
    if (error_m > config_.corridor_m) {
      out.report(Fault::kTrackingCorridor, kBody[b], error_m, config_.corridor_m);
    } else if (error_m > config_.warning_m) {
      out.report(Fault::kTrackingWarning, kBody[b], error_m, config_.warning_m);
    }
  }
}

}  // namespace hitch::supervisor
