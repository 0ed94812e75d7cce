#include "supervisor/monitors/can_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::supervisor {

void CanMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  const CanInput& can = in.can;
  oldest_age_s_ = 0.0;
  if (!can.present) {
    if (config_.required) out.report(Fault::kHealthMissing, "can", 1.0, 0.0);
    return;
  }
  // A bus that fails every restart is no outage to wait out: the budget's own subject stops.
  if (can.bus_off_gave_up) {
    out.report(Fault::kCanBusOff, "restart_budget", static_cast<double>(can.bus_off_restarts), 0.0);
  } else if (can.bus_off) {
    out.report(Fault::kCanBusOff, "can", 1.0, 0.0);
  }
  if (can.error_passive) out.report(Fault::kCanErrorPassive, "can", 1.0, 0.0);
  if (can.link_down) out.report(Fault::kCanLinkDown, "can", 1.0, 0.0);
  if (static_cast<int>(can.refused_send_streak) >= config_.refused_send_streak) {
    out.report(Fault::kCanSendRefused, "can", static_cast<double>(can.refused_send_streak),
               static_cast<double>(config_.refused_send_streak));
  }
  const int needed = std::min(config_.corrupt_failures, kMaxCorruptFailures);
  for (std::size_t i = 0; i < config_.messages.size() && i < tracked_.size(); ++i) {
    const CanMessageConfig& cfg = config_.messages[i];
    const CanMessageInput& message = can.messages[i];
    Tracked& tracked = tracked_[i];
    const char* name = cfg.name.c_str();
    // Never received: its age counts from the first tick.
    const double age_s = !message.present || message.age_s == kNever ? ctx.t_s - ctx.start_s : message.age_s;
    if (age_s > cfg.max_age_s) out.report(Fault::kCanMessageLost, name, age_s, cfg.max_age_s, cfg.action);
    oldest_age_s_ = std::isnan(age_s) ? kNever : std::max(oldest_age_s_, age_s);
    if (!message.present) continue;

    const std::uint64_t failures = message.counter_failures + message.checksum_failures;
    if (tracked.seen && failures > tracked.failures) {
      const std::uint64_t added = std::min<std::uint64_t>(failures - tracked.failures, kMaxCorruptFailures);
      for (std::uint64_t k = 0; k < added; ++k) {
        tracked.failure_s[static_cast<std::size_t>(tracked.next)] = ctx.t_s;
        tracked.next = (tracked.next + 1) % kMaxCorruptFailures;
        tracked.count = std::min(tracked.count + 1, kMaxCorruptFailures);
      }
    }
    tracked.seen = true;
    tracked.failures = failures;
    if (tracked.count >= needed) {
      // The needed-th newest failure is within the window: that many failed in the window.
      const int idx = (tracked.next - needed + kMaxCorruptFailures) % kMaxCorruptFailures;
      const double oldest_s = tracked.failure_s[static_cast<std::size_t>(idx)];
      if (ctx.t_s - oldest_s <= config_.corrupt_window_s) {
        out.report(Fault::kCanCorrupt, name, static_cast<double>(needed), config_.corrupt_window_s);
      }
    }
  }
}

}  // namespace hitch::supervisor
