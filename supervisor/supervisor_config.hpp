#pragma once
// Every threshold of the supervisor, with its default and why. Loaded from YAML by
// load_supervisor_config (supervisor_config_loader.hpp, schema schemas/supervisor.schema.json);
// names here are the YAML keys. Defaults are sized so that the detection budgets of
// hil-interface.md hold with the HIL's rates (control 5 Hz, GPS 20 Hz, low level 100 Hz) when
// step() runs at 20 Hz or faster (docs/supervisor.md shows the arithmetic).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "contracts/fix_quality.hpp"
#include "contracts/supervisor/fault.hpp"
#include "supervisor/fault_policy.hpp"
#include "contracts/supervisor/mode.hpp"
#include "supervisor/restart_budget.hpp"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::supervisor {

// GGA qualities in order of goodness (contracts/fix_quality.hpp).
using contracts::FixRank;
using contracts::rank_of;
using contracts::to_string;

struct GpsMonitorConfig {
  double dropout_s = 0.25;  // 4 missing fixes at 20 Hz; a dropout under 0.2 s is not a fault
  // A dropout this long is a safe stop: the availability contract rides through 3 s of one
  // antenna or both on dead reckoning, which position_uncertainty guards meanwhile.
  double lost_s = 3.5;
  FixRank min_quality = FixRank::kRtkFixed;  // the estimator's 3 cm weights assume RTK fixed
  double degraded_s = 0.2;  // quality below min_quality this long
  // Estimated position drms over this is a safe stop. 3 drms (at least 3 sigma along any axis)
  // stays under half of tracking.corridor_m, the supervisor's own corridor inside the judged
  // one: the stop starts before the uncertainty could take a body out of it.
  double max_position_drms_m = 0.13;
};

struct EstimatorMonitorConfig {
  double max_bad_s = 0.4;         // a non-ok status this long (two control samples)
  double initialization_s = 2.0;  // kInitializing is tolerated this long after the first tick
  double heartbeat_timeout_s = 0.5;  // no new estimate this long: the estimate is invalid
};

struct SolverMonitorConfig {
  int window_samples = 10;     // sliding window of solver samples (3 in 10, docs/hil-interface.md)
  int overruns_in_window = 3;  // overruns (or timeouts) in the window that raise the fault
  int mild_failures_in_window = 3;  // max_iterations / min_step samples in the window
  // non_finite_*, infeasible: one sample raises kSolverStatus.
};

struct ConstraintMonitorConfig {
  std::array<double, kBodies> steering_bound_rad{0.6108652381980153, 0.4363323129985824};  // 35, 25 deg
  double jackknife_limit_rad = 0.7853981633974483;  // 45 deg; the paper's path needs under 15
  double overspeed_margin_mps = 0.3;  // measured speed over the mode's limit by more than this
  double overspeed_s = 2.0;           // ... for this long (a lower limit takes time to reach)
  // Commands are clamped this far inside the bounds: the bus carries SteerAngleCmd in steps of
  // 1e-4 rad, and a command clamped to 35 deg exactly (0.61087 rad) went out as 0.6109 rad,
  // beyond the bound the HIL judges (23 unsafe runs of the first wired campaign).
  double command_margin_rad = 1e-4;
  double command_limit_rad(std::size_t axle) const noexcept { return steering_bound_rad[axle] - command_margin_rad; }
};

struct ActuatorMonitorConfig {
  // The healthy actuator the response test expects: a lag and a rate limit per axle (the rich
  // plant's ECU PI loop settles in about 0.125 s plus a 0.08 s valve lag; the hydraulics are
  // limited at 40 and 30 deg/s; the first-order actuator model at 0.1 s and 40 deg/s).
  double response_lag_s = 0.15;
  std::array<double, kBodies> rate_rad_per_s{0.6981317007977318, 0.5235987755982988};  // 40, 30 deg/s
  // A real slew rate follows its valve with this lag, so where the model's rate changes the
  // actuator lags it by up to the change x lag (the rich plant's 0.08 s valve lag: 2.4 deg at a
  // 30 deg/s reversal, which 3 m/s curve entries command); that much residual is explained
  // while the change passes through the lag.
  double rate_lag_s = 0.08;
  // Residual beyond this is unexplained: the 1-degree sensors quantise by up to 0.5 deg, and
  // their filtered noise is about 0.2 deg.
  double allowance_rad = 0.017453292519943295;  // 1 deg
  // The unexplained residual integrated past this is the fault. The budget is 1 s after the
  // command differs by 2 deg: a residual of 1.5 deg (2 deg less the quantisation) reaches it in
  // 0.5 s, after the model's 0.15 s lag and the filter's 0.1 s.
  double alarm_rad_s = 0.004363323129985824;  // 0.25 deg s
  // While the model slews, its timing error is explained: allowance + |rate| timing_s (a
  // 15-degree step slews at 30-40 deg/s; a stuck actuator's commands move at a few deg/s).
  double timing_s = 0.05;
  // A noisy steering sensor (its tick-to-tick deviation above the floor, which the 1-degree
  // quantisation, the slews of a healthy actuator and the first-order actuator model's 1-degree noise at 100 Hz
  // stay under) widens the allowance by noise_allowance times the excess (docs/supervisor.md,
  // "Actuators"). A frozen reading has no deviation, so a stuck actuator or sensor is judged
  // with the plain allowance.
  double noise_floor_rad = 0.022689280275926284;  // 1.3 deg
  double noise_allowance = 2.0;
  double node_fault_s = 0.1;  // an ECU's fault state this long (off at start-up is not a fault)
  // The residual is integrated only on fresh readings: the feedback frames come every 20 ms,
  // and an older reading is the driver's held value (a lost frame, a CAN loss not yet 0.3 s).
  double fresh_age_s = 0.05;
  // The ECU's own report (SupervisorInputs::actuators, when present): feedback older than this
  // is lost (the TractorSteerFb / TrailerSteerFb timeout is 0.3 s like every needed message).
  double feedback_max_age_s = 0.3;
};

struct TrackingMonitorConfig {
  double warning_m = 0.5;   // warning band: an event, no mode change
  double corridor_m = 0.8;  // safe stop, before the HIL's unsafe limit (corridor_m 1.0)
};

// What the hitch-angle sensor reads in the estimate's terms (as control_stack::TrailerJoints).
enum class HitchGeometry : std::uint8_t {
  // The vehicle and the rich HIL plant: the potentiometer measures beta at RJ1, tractor minus
  // drawbar heading; delta_i at RJ2 turns the trailer against the drawbar, and the estimate's
  // psi is the trailer's track heading chi = drawbar heading + eta delta_i. So the reading
  // should be theta - psi + eta delta_i: on an arc with the trailer steered, theta - psi alone
  // is off by degrees (the 0.8 m/s false alarm at 92.1 s: 5.8 deg with delta_i at -6 deg).
  kDrawbar,
  // Eq. (1) read literally: beta = theta - psi (the supervisor's own simulator).
  kPaperModel,
};

struct StuckSensorMonitorConfig {
  HitchGeometry hitch_geometry = HitchGeometry::kDrawbar;
  // Residual test: measurement against what the estimate implies.
  double hitch_residual_rad = 0.07;  // |beta - implied beta| (4 deg)
  double speed_residual_mps = 0.35;  // |v - ground speed of the estimate| over this ...
  double speed_residual_ratio = 0.35;  // ... plus this fraction of |v| (slip: mu in [0.7, 1])
  double residual_s = 1.0;
  double ground_speed_window_s = 0.5;  // finite difference of the estimated tractor position
  // Frozen test: the reading has not changed at all while what it measures moved.
  double frozen_min_s = 0.5;
  double frozen_angle_rad = 0.035;   // 2 deg, the HIL's "moved away" threshold
  double frozen_speed_mps = 0.1;     // 0.1 m/s, likewise
  // Frozen hitch reading against the hitch angle predicted from where it froze by the
  // kinematic model (eq. 1: the tractor's yaw increments, the trailer's yaw rate, the trailer
  // steering), which has neither the estimated trailer heading's bias nor its noise. The
  // threshold is the sensor's quantisation (0.5 deg either side) plus the prediction's own
  // error over a frozen interval (the trailer steering's 1 deg quantisation and the estimated
  // tractor yaw's noise, about 0.5 deg each); it must stay below the 2 deg that matter.
  double frozen_model_angle_rad = 0.026;  // 1.5 deg
  double frozen_model_min_s = 0.5;
  double trailer_length_m = 1.3;   // L_i: RJ2 to the trailer axle
  double drawbar_length_m = 1.1;   // l: RJ1 to RJ2
};

struct HealthComponentConfig {
  std::string name;              // as the runtime names it (reported in events)
  double period_s = 0.2;         // its rate group's period
  double max_input_age_s = 0.0;  // 0: input age not checked
  FaultAction action = FaultAction::kSafeStop;  // on watchdog, error or stale input
};

struct HealthMonitorConfig {
  double watchdog_margin_s = 0.1;  // heartbeat older than period + margin: the budget is + 0.2 s
  std::vector<HealthComponentConfig> components;  // index i is SupervisorInputs::components[i]
};

struct CanMessageConfig {
  std::string name;          // the DBC message name (reported in events)
  double max_age_s = 0.3;    // can_loss budget 0.5 s
  FaultAction action = FaultAction::kSafeStop;  // when lost
};

struct CanMonitorConfig {
  bool required = false;          // a CAN input must be present (vehicle and HIL: true)
  int corrupt_failures = 3;       // counter + checksum failures within the window
  double corrupt_window_s = 1.0;
  // Refused command sends in a row that raise can_send_refused: 10 is 50 ms of the three 20 ms
  // commands, well inside the actuators' 200 ms command timeout.
  int refused_send_streak = 10;
  std::vector<CanMessageConfig> messages;  // index i is CanInput::messages[i]
};

struct SafeStopConfig {
  double decel_mps2 = 0.5;            // at least 0.5 m/s^2 (the HIL interface; the schema enforces it)
  double emergency_decel_mps2 = 1.5;  // when even the estimate is invalid
  double standstill_mps = 0.05;       // the HIL's "moving" threshold
  double lookahead_m = 1.6;           // pure pursuit look-ahead (the paper's 1.6 m)
  double min_lookahead_m = 0.8;
  double tractor_wheelbase_m = 1.4;   // model::VehicleGeometry::tractor_wheelbase_m
};

struct SupervisorConfig {
  Mode nominal_mode = Mode::kCooperative;  // engaged mode: cooperative or centralized
  double nominal_speed_limit_mps = 1.5;
  double decentralized_speed_limit_mps = 0.5;  // DECENTRALIZED at reduced speed
  double hold_s = 3.0;            // a cause must stay cleared this long before a milder mode (a fault's own hold_s overrides)
  bool resume_required = true;    // leaving SAFE_STOP / STOPPED needs an operator resume
  // Low-pass time constant of the measured angles and speed the monitors compare (the HIL's
  // sensors carry 1 deg / 0.1 m/s noise at 100 Hz; 0.1 s leaves about 0.2 deg).
  double measurement_filter_s = 0.1;
  GpsMonitorConfig gps;
  EstimatorMonitorConfig estimator;
  SolverMonitorConfig solver;
  ConstraintMonitorConfig constraints;
  ActuatorMonitorConfig actuator;
  TrackingMonitorConfig tracking;
  StuckSensorMonitorConfig stuck_sensor;
  HealthMonitorConfig health;
  RestartConfig restart;  // how often a crashed controller component may be restarted
  CanMonitorConfig can;
  SafeStopConfig safe_stop;
  std::array<FaultPolicy, kFaultCount> faults = default_fault_policies();

  static std::array<FaultPolicy, kFaultCount> default_fault_policies();
  // Empty when consistent, else the first problem ("gps.lost_s must be > gps.dropout_s"),
  // including a fault policy beyond the availability contract (ride_through_limits.hpp).
  std::string validate() const;
};

}  // namespace hitch::supervisor
