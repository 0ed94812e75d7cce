#include "supervisor/monitors/estimator_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::supervisor {

bool EstimatorMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  const EstimatorInput& est = in.estimator;
  if (!seen_heartbeat_ || est.heartbeat != last_heartbeat_) {
    if (est.present) {
      seen_heartbeat_ = true;
      last_heartbeat_ = est.heartbeat;
      last_heartbeat_s_ = ctx.t_s;
      last_estimate_s_ = ctx.t_s;
    }
  }
  const SolverInput& solver = in.solvers[static_cast<std::size_t>(SolverSlot::kEstimator)];
  if (seen_heartbeat_ && solver.present && solver.overrun && solver.heartbeat != last_overrun_beat_) {
    last_heartbeat_s_ = ctx.t_s;
  }
  last_overrun_beat_ = solver.heartbeat;
  const double since_start_s = ctx.t_s - ctx.start_s;
  const double silent_s = seen_heartbeat_ ? ctx.t_s - last_heartbeat_s_ : since_start_s;
  const bool stalled = silent_s > config_.heartbeat_timeout_s;
  const bool usable_status = est.status == EstimatorStatus::kOk || est.status == EstimatorStatus::kRejectedFrame;
  // At start-up the estimator waits for a fix of both bodies: tolerated for initialization_s.
  const bool starting = since_start_s <= config_.initialization_s &&
                        (!est.present || est.status == EstimatorStatus::kInitializing);
  const bool bad = !starting && (!est.present || stalled || !usable_status);
  if (bad_.update(bad, ctx.t_s, config_.max_bad_s)) {
    // value: the status code, or -1 when the estimate is missing or stalled.
    const bool silent = !est.present || stalled;
    out.report(Fault::kEstimatorFailed, silent ? "heartbeat" : to_string(est.status),
               silent ? silent_s : static_cast<double>(est.status),
               silent ? config_.heartbeat_timeout_s : config_.max_bad_s);
  }

  // A count that goes back is a restarted estimator component, not a reset: it is taken as is.
  if (est.present && est.prior_resets > prior_resets_) {
    out.report(Fault::kEstimatorPriorReset, "estimator", static_cast<double>(est.prior_resets),
               static_cast<double>(prior_resets_));
  }
  if (est.present) prior_resets_ = est.prior_resets;

  const bool finite_pose = std::isfinite(est.tractor_x_m) && std::isfinite(est.tractor_y_m) &&
                           std::isfinite(est.tractor_yaw_rad) && std::isfinite(est.trailer_x_m) &&
                           std::isfinite(est.trailer_y_m) && std::isfinite(est.trailer_yaw_rad);
  const double drms = std::max(est.tractor_position_drms_m, est.trailer_position_drms_m);
  // Valid needs an estimate of its own within the timeout: a late one keeps the estimator from
  // failing, not its old pose from being used.
  const bool fresh = seen_heartbeat_ && ctx.t_s - last_estimate_s_ <= config_.heartbeat_timeout_s;
  return est.present && !stalled && fresh && usable_status && finite_pose && drms <= max_drms_m_;
}

}  // namespace hitch::supervisor
