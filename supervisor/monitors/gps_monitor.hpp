#pragma once
// GPS: fix age per antenna (dropout, then lost), GGA fix quality, jumps the estimator
// rejected, and the estimator's position uncertainty (docs/hil-interface.md: dropout over 0.2 s to
// DECENTRALIZED; over 2 s, or uncertainty over 0.3 m, to SAFE_STOP). Fixes that keep arriving
// while the estimator has accepted none for lost_s are lost too: in the campaign a degraded
// receiver's fixes were gated out for tens of seconds while the estimate drifted past the
// corridor with its uncertainty still under 0.3 m.
#include <array>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"
#include "supervisor/monitors/timing.hpp"

namespace hitch::supervisor {

class GpsMonitor {
 public:
  explicit GpsMonitor(const GpsMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  GpsMonitorConfig config_;
  std::array<Persistence, kBodies> degraded_{};
};

}  // namespace hitch::supervisor
