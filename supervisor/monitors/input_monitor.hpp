#pragma once
// Bad input: a NaN anywhere the supervisor reads a number is a fault, never a crash
// and never ignored. Infinity is allowed only where it means "never" (fix and message ages,
// position uncertainty before the first estimate).
#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"

namespace hitch::supervisor {

class InputMonitor {
 public:
  InputMonitor(const HealthMonitorConfig& health, const CanMonitorConfig& can) noexcept
      : components_(static_cast<int>(health.components.size())), messages_(static_cast<int>(can.messages.size())) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) const noexcept;

 private:
  int components_;
  int messages_;
};

}  // namespace hitch::supervisor
