#pragma once
// Component health (Autoware's MRM handler: a stale health input is itself a fault): the
// heartbeat must advance within one period plus watchdog_margin_s; the runtime's own watchdog
// flag, an error state or a growing error count, and an input older than its maximum age are
// faults; a configured component without a health input at all is health_missing.
#include <array>
#include <cstdint>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"

namespace hitch::supervisor {

class HealthMonitor {
 public:
  explicit HealthMonitor(const HealthMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  struct Tracked {
    bool seen = false;
    std::uint64_t steps = 0;
    std::uint32_t errors = 0;
    double last_beat_s = 0.0;
  };
  const HealthMonitorConfig& config_;  // the supervisor's copy: outlives the monitor
  std::array<Tracked, kMaxComponents> tracked_{};
};

}  // namespace hitch::supervisor
