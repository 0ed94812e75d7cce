#include "supervisor/supervisor_config.hpp"

#include <cmath>

#include "supervisor/monitors/can_monitor.hpp"
#include "supervisor/ride_through_limits.hpp"

namespace hitch::supervisor {

// The fail-operational policy (docs/supervisor.md, "Responses", says why each is safe): a
// fault in the availability contract's ride-through column degrades the mode or the speed and
// recovers by itself; one in its may-stop column stops, and the ones an operator must look at
// latch.
std::array<FaultPolicy, kFaultCount> SupervisorConfig::default_fault_policies() {
  std::array<FaultPolicy, kFaultCount> p{};
  const auto set = [&p](Fault fault, FaultAction action, bool latching) -> FaultPolicy& {
    FaultPolicy& policy = p[static_cast<std::size_t>(index_of(fault))];
    policy.action = action;
    policy.latching = latching;
    return policy;
  };
  const auto ride = [](FaultAction action, double ride_through_s, FaultAction then) {
    FaultResponse r;
    r.action = action;
    r.ride_through_s = ride_through_s;
    r.then = then;
    return r;
  };
  set(Fault::kGpsDropout, FaultAction::kDecentralized, false).hold_s = 1.0;
  set(Fault::kGpsLost, FaultAction::kSafeStop, false);
  set(Fault::kGpsDegraded, FaultAction::kDecentralized, false);
  set(Fault::kGpsJump, FaultAction::kReport, false);
  set(Fault::kPositionUncertainty, FaultAction::kSafeStop, false);
  set(Fault::kEstimatorFailed, FaultAction::kSafeStop, false);
  {
    // A late controller result is replaced by its previous plan, shifted (control_stack): the
    // controllers ride through any overrun in DECENTRALIZED; a late estimator for up to 3 s.
    FaultPolicy& overrun = set(Fault::kSolverOverrun, FaultAction::kDecentralized, false);
    overrun.hold_s = 1.0;
    // Raised after 3 late samples, cleared when the window of 10 has drained (8 samples at the
    // estimator's 20 Hz): a 3 s overrun is active for about 3.25 s.
    FaultResponse estimator = ride(FaultAction::kDecentralized, 3.4, FaultAction::kSafeStop);
    estimator.hold_s = 1.0;
    overrun.subjects.push_back({"estimator", estimator});
  }
  set(Fault::kSolverStatus, FaultAction::kEscalate, false);
  {
    // One signal's NaN is replaced by the estimate for up to 1 s (the contract's ride-through).
    FaultPolicy& nan = set(Fault::kNonFiniteInput, FaultAction::kDecentralized, false);
    static_cast<FaultResponse&>(nan) = ride(FaultAction::kDecentralized, 1.05, FaultAction::kSafeStop);
    nan.hold_s = 1.0;
  }
  set(Fault::kCommandOutOfBounds, FaultAction::kDecentralized, false);
  set(Fault::kActuatorMismatch, FaultAction::kSafeStop, true);
  set(Fault::kJackknife, FaultAction::kSafeStop, false);
  set(Fault::kTrackingWarning, FaultAction::kReport, false);
  set(Fault::kTrackingCorridor, FaultAction::kSafeStop, false);
  set(Fault::kOverspeed, FaultAction::kSafeStop, false);
  {
    // The hitch angle and the speed are observable from the two antennas and the encoders: a
    // stuck one is taken from the estimate in DECENTRALIZED. A stuck steering sensor stops.
    FaultPolicy& stuck = set(Fault::kSensorStuck, FaultAction::kSafeStop, true);
    for (const char* observable : {"hitch_angle", "speed"}) {
      FaultResponse r;
      r.action = FaultAction::kDecentralized;
      stuck.subjects.push_back({observable, r});
    }
  }
  {
    // A crashed controller is restarted (SupervisorConfig::restart) and its absence covered by the
    // fallback set; the references in force meanwhile are the last ones. Its watchdog stops
    // the vehicle only when no controller answers for 1 s (a restart refused, or failed).
    FaultPolicy& watchdog = set(Fault::kWatchdog, FaultAction::kSafeStop, false);
    FaultResponse controller = ride(FaultAction::kDecentralized, 1.0, FaultAction::kSafeStop);
    controller.hold_s = 1.0;
    watchdog.subjects.push_back({"controller", controller});
  }
  set(Fault::kComponentError, FaultAction::kSafeStop, false);
  set(Fault::kStaleInput, FaultAction::kSafeStop, false);
  set(Fault::kHealthMissing, FaultAction::kSafeStop, false);
  {
    // The actuator ECUs hold and brake 200 ms after their last command: a bus-off shorter
    // than that is ridden through in DECENTRALIZED (ISO 11898 recovery takes 128 x 11 bits).
    FaultPolicy& bus_off = set(Fault::kCanBusOff, FaultAction::kDecentralized, false);
    static_cast<FaultResponse&>(bus_off) = ride(FaultAction::kDecentralized, 0.18, FaultAction::kSafeStop);
    bus_off.hold_s = 1.0;
    // The driver's restart budget spent (every restart of its window failed again): a bus that
    // keeps failing, not an outage to wait out. Stop at once, and for an operator to look.
    FaultResponse spent;
    spent.action = FaultAction::kSafeStop;
    spent.latching = true;
    bus_off.subjects.push_back({"restart_budget", spent});
  }
  set(Fault::kCanMessageLost, FaultAction::kSafeStop, false);
  set(Fault::kCanCorrupt, FaultAction::kReport, false);
  set(Fault::kActuatorHolding, FaultAction::kSafeStop, false);
  set(Fault::kCanErrorPassive, FaultAction::kReport, false);
  {
    // What a bus-off looks like from the sender: the same ride-through, the same reason.
    FaultPolicy& refused = set(Fault::kCanSendRefused, FaultAction::kDecentralized, false);
    static_cast<FaultResponse&>(refused) = ride(FaultAction::kDecentralized, 0.18, FaultAction::kSafeStop);
    refused.hold_s = 1.0;
  }
  set(Fault::kCanLinkDown, FaultAction::kSafeStop, false);
  // The estimate goes on from the start covariance around its last finite state: the fallback
  // set for the 2 s the window (0.5 s) needs to refill a few times and the slips to settle.
  set(Fault::kEstimatorPriorReset, FaultAction::kDecentralized, false).hold_s = 2.0;
  return p;
}

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string SupervisorConfig::validate() const {
  if (nominal_mode != Mode::kCooperative && nominal_mode != Mode::kCentralized && nominal_mode != Mode::kDecentralized) {
    return "nominal_mode must be cooperative, centralized or decentralized";
  }
  if (!positive(nominal_speed_limit_mps)) return "nominal_speed_limit_mps must be > 0";
  if (!positive(decentralized_speed_limit_mps)) return "decentralized_speed_limit_mps must be > 0";
  if (!non_negative(hold_s)) return "hold_s must be >= 0";
  if (!non_negative(measurement_filter_s)) return "measurement_filter_s must be >= 0";
  if (!positive(gps.dropout_s)) return "gps.dropout_s must be > 0";
  if (!(gps.lost_s > gps.dropout_s) || !std::isfinite(gps.lost_s)) return "gps.lost_s must be > gps.dropout_s";
  if (!non_negative(gps.degraded_s)) return "gps.degraded_s must be >= 0";
  if (!positive(gps.max_position_drms_m)) return "gps.max_position_drms_m must be > 0";
  if (!non_negative(estimator.max_bad_s)) return "estimator.max_bad_s must be >= 0";
  if (!non_negative(estimator.initialization_s)) return "estimator.initialization_s must be >= 0";
  if (!positive(estimator.heartbeat_timeout_s)) return "estimator.heartbeat_timeout_s must be > 0";
  if (solver.window_samples < 1 || solver.window_samples > 64) return "solver.window_samples must be in [1, 64]";
  if (solver.overruns_in_window < 1 || solver.overruns_in_window > solver.window_samples) {
    return "solver.overruns_in_window must be in [1, solver.window_samples]";
  }
  if (solver.mild_failures_in_window < 1 || solver.mild_failures_in_window > solver.window_samples) {
    return "solver.mild_failures_in_window must be in [1, solver.window_samples]";
  }
  for (double bound : constraints.steering_bound_rad) {
    if (!positive(bound)) return "constraints: steering bounds must be > 0";
  }
  if (!positive(constraints.jackknife_limit_rad)) return "constraints.jackknife_limit_rad must be > 0";
  if (!non_negative(constraints.overspeed_margin_mps)) return "constraints.overspeed_margin_mps must be >= 0";
  if (!non_negative(constraints.overspeed_s)) return "constraints.overspeed_s must be >= 0";
  if (!non_negative(constraints.command_margin_rad) || constraints.command_margin_rad >= constraints.steering_bound_rad[1] ||
      constraints.command_margin_rad >= constraints.steering_bound_rad[0]) {
    return "constraints.command_margin_rad must be >= 0 and below the steering bounds";
  }
  if (!positive(actuator.response_lag_s)) return "actuator.response_lag_s must be > 0";
  if (!positive(actuator.rate_rad_per_s[0])) return "actuator.tractor_rate_rad_per_s must be > 0";
  if (!positive(actuator.rate_rad_per_s[1])) return "actuator.trailer_rate_rad_per_s must be > 0";
  if (!non_negative(actuator.rate_lag_s)) return "actuator.rate_lag_s must be >= 0";
  if (!positive(actuator.allowance_rad)) return "actuator.allowance_rad must be > 0";
  if (!positive(actuator.alarm_rad_s)) return "actuator.alarm_rad_s must be > 0";
  if (!non_negative(actuator.timing_s)) return "actuator.timing_s must be >= 0";
  if (!non_negative(actuator.noise_floor_rad)) return "actuator.noise_floor_rad must be >= 0";
  if (!non_negative(actuator.noise_allowance)) return "actuator.noise_allowance must be >= 0";
  if (!non_negative(actuator.node_fault_s)) return "actuator.node_fault_s must be >= 0";
  if (!positive(actuator.fresh_age_s)) return "actuator.fresh_age_s must be > 0";
  if (!positive(actuator.feedback_max_age_s)) return "actuator.feedback_max_age_s must be > 0";
  if (!positive(tracking.warning_m)) return "tracking.warning_m must be > 0";
  if (!(tracking.corridor_m > tracking.warning_m) || !std::isfinite(tracking.corridor_m)) {
    return "tracking.corridor_m must be > tracking.warning_m";
  }
  const StuckSensorMonitorConfig& s = stuck_sensor;
  if (!positive(s.hitch_residual_rad) || !positive(s.speed_residual_mps) || !non_negative(s.speed_residual_ratio) ||
      !non_negative(s.residual_s) || !positive(s.ground_speed_window_s) || !positive(s.frozen_min_s) ||
      !positive(s.frozen_angle_rad) || !positive(s.frozen_speed_mps) || !positive(s.frozen_model_angle_rad) ||
      !positive(s.frozen_model_min_s) || !positive(s.trailer_length_m) || !non_negative(s.drawbar_length_m)) {
    return "stuck_sensor: thresholds and windows must be > 0 (ratio and residual_s >= 0)";
  }
  if (!non_negative(health.watchdog_margin_s)) return "health.watchdog_margin_s must be >= 0";
  if (restart.max_restarts < 0 || restart.max_restarts > kMaxRestartsTracked) {
    return "restart.max_restarts must be in [0, " + std::to_string(kMaxRestartsTracked) + "]";
  }
  if (!non_negative(restart.window_s)) return "restart.window_s must be >= 0";
  if (health.components.size() > static_cast<std::size_t>(kMaxComponents)) {
    return "health.components: at most " + std::to_string(kMaxComponents) + " components";
  }
  for (const HealthComponentConfig& c : health.components) {
    if (c.name.empty()) return "health.components: every component needs a name";
    if (!positive(c.period_s)) return "health.components." + c.name + ".period_s must be > 0";
    if (!non_negative(c.max_input_age_s)) return "health.components." + c.name + ".max_input_age_s must be >= 0";
  }
  if (can.messages.size() > static_cast<std::size_t>(kMaxCanMessages)) {
    return "can.messages: at most " + std::to_string(kMaxCanMessages) + " messages";
  }
  if (can.corrupt_failures < 1 || can.corrupt_failures > kMaxCorruptFailures) {
    return "can.corrupt_failures must be in [1, " + std::to_string(kMaxCorruptFailures) + "]";
  }
  if (!positive(can.corrupt_window_s)) return "can.corrupt_window_s must be > 0";
  if (can.refused_send_streak < 1) return "can.refused_send_streak must be >= 1";
  for (const CanMessageConfig& m : can.messages) {
    if (m.name.empty()) return "can.messages: every message needs a name";
    if (!positive(m.max_age_s)) return "can.messages." + m.name + ".max_age_s must be > 0";
  }
  if (!(safe_stop.decel_mps2 >= 0.5) || !std::isfinite(safe_stop.decel_mps2)) {
    return "safe_stop.decel_mps2 must be >= 0.5";
  }
  if (!(safe_stop.emergency_decel_mps2 >= safe_stop.decel_mps2) || !std::isfinite(safe_stop.emergency_decel_mps2)) {
    return "safe_stop.emergency_decel_mps2 must be >= safe_stop.decel_mps2";
  }
  if (!positive(safe_stop.standstill_mps)) return "safe_stop.standstill_mps must be > 0";
  if (!positive(safe_stop.min_lookahead_m) || !(safe_stop.lookahead_m >= safe_stop.min_lookahead_m)) {
    return "safe_stop.lookahead_m must be >= safe_stop.min_lookahead_m > 0";
  }
  if (!positive(safe_stop.tractor_wheelbase_m)) return "safe_stop.tractor_wheelbase_m must be > 0";
  return check_fault_policies(*this);
}

}  // namespace hitch::supervisor
