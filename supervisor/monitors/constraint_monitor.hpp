#pragma once
// Constraints while engaged: steering commands beyond their bounds (the supervisor clamps
// them; the fault says the controller misbehaved), the hitch angle beyond its jackknife limit,
// and the measured speed above the mode's limit.
#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"
#include "supervisor/monitors/timing.hpp"

namespace hitch::supervisor {

class ConstraintMonitor {
 public:
  explicit ConstraintMonitor(const ConstraintMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  ConstraintMonitorConfig config_;
  Persistence overspeed_;
};

class TrackingMonitor {
 public:
  explicit TrackingMonitor(const TrackingMonitorConfig& config) noexcept : config_(config) {}
  // Only in tracking modes: the error is the tracking controllers' (a safe stop's is bounded
  // by its own pure pursuit, and a standing vehicle is not tracking).
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) const noexcept;

 private:
  TrackingMonitorConfig config_;
};

}  // namespace hitch::supervisor
