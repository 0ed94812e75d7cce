#include "supervisor/monitors/health_monitor.hpp"

namespace hitch::supervisor {

void HealthMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  for (std::size_t i = 0; i < config_.components.size() && i < tracked_.size(); ++i) {
    const HealthComponentConfig& cfg = config_.components[i];
    const ComponentHealthInput& input = in.components[i];
    Tracked& tracked = tracked_[i];
    const char* name = cfg.name.c_str();
    const double timeout_s = cfg.period_s + config_.watchdog_margin_s;
    if (!input.present) {
      // Nothing received yet: allowed for one period after the start, then a fault.
      const double silent_s = tracked.seen ? ctx.t_s - tracked.last_beat_s : ctx.t_s - ctx.start_s;
      if (silent_s > timeout_s) out.report(Fault::kHealthMissing, name, silent_s, timeout_s, cfg.action);
      continue;
    }
    const rt::ComponentHealth& health = input.health;
    if (!tracked.seen || health.steps != tracked.steps) {
      tracked.last_beat_s = ctx.t_s;
      tracked.steps = health.steps;
    }
    const bool new_errors = tracked.seen && health.errors > tracked.errors;
    tracked.errors = health.errors;
    tracked.seen = true;

    const double beat_age_s = ctx.t_s - tracked.last_beat_s;
    if (health.watchdog_expired || beat_age_s > timeout_s) {
      out.report(Fault::kWatchdog, name, beat_age_s, timeout_s, cfg.action);
    }
    if (health.state == rt::LifecycleState::error || new_errors) {
      out.report(Fault::kComponentError, name, static_cast<double>(health.errors), 0.0, cfg.action);
    }
    if (cfg.max_input_age_s > 0.0 && input.newest_input_age_s > cfg.max_input_age_s) {
      out.report(Fault::kStaleInput, name, input.newest_input_age_s, cfg.max_input_age_s, cfg.action);
    }
  }
}

}  // namespace hitch::supervisor
