#pragma once
// The estimator: a status other than ok (or a single rejected frame) for max_bad_s, or no new
// estimate for heartbeat_timeout_s, is estimator_failed. It also decides whether the estimate
// is valid for the safe stop's pure pursuit (else the stop is an emergency stop). A release of
// the estimator that came too late (its solver slot reports an overrun) is not silence: the
// estimator runs, slowly, and solver_overrun's own policy (ride through up to 3 s) answers it.
// An estimate whose arrival cost was reset (its prior_resets count advanced) is
// estimator_prior_reset for that tick: the estimate goes on, less certain until the window
// has refilled, and the policy's hold time covers the re-convergence.
#include <cstdint>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"
#include "supervisor/monitors/timing.hpp"

namespace hitch::supervisor {

class EstimatorMonitor {
 public:
  EstimatorMonitor(const EstimatorMonitorConfig& estimator, const GpsMonitorConfig& gps) noexcept
      : config_(estimator), max_drms_m_(gps.max_position_drms_m) {}
  // Returns whether the estimate is valid this tick.
  bool evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  EstimatorMonitorConfig config_;
  double max_drms_m_;
  bool seen_heartbeat_ = false;
  std::uint64_t last_heartbeat_ = 0;
  double last_heartbeat_s_ = 0.0;
  std::uint64_t last_overrun_beat_ = 0;
  double last_estimate_s_ = 0.0;
  std::uint64_t prior_resets_ = 0;  // the count the previous estimate reported
  Persistence bad_;
};

}  // namespace hitch::supervisor
