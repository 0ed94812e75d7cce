#pragma once
// What the supervisor reads each tick: plain values in fixed-size arrays, no strings or
// vectors, all times in seconds of the clock the caller steps it with (simulated in the HIL).
// Every field has a default that means "nothing received", so a caller that forgets to fill a
// configured source makes a fault, never a silent pass.
#include <array>
#include <cstdint>
#include <limits>

#include "contracts/fix_quality.hpp"
#include "contracts/solve_status.hpp"
#include "framework/runtime/health.hpp"
#include "contracts/supervisor/measured_signals.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::supervisor {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

enum class Body : std::uint8_t { kTractor = 0, kTrailer = 1 };
inline constexpr int kBodies = 2;  // antennas, steered axles and tracked bodies alike

// Solver components the HIL names (scenario `solver_overrun.component`).
enum class SolverSlot : std::uint8_t { kTractor = 0, kTrailer, kCentralized, kEstimator };
inline constexpr int kSolverSlots = 4;
const char* to_string(SolverSlot slot) noexcept;  // "tractor", "trailer", "centralized", "estimator"

inline constexpr int kMaxComponents = 16;
inline constexpr int kMaxCanMessages = 16;

struct GpsInput {
  bool has_fix = false;        // a valid fix arrived at least once
  double fix_age_s = kNever;   // since the newest valid fix (ReceiverFixTracker::fix_age_s)
  contracts::FixQuality quality = contracts::FixQuality::kInvalid;  // of the newest GGA
  bool jump_rejected = false;  // the estimator rejected this antenna's fix as a jump this tick
};

// Mirrors nmhe::NmheStatus (same order; components/estimator/estimate_adapter.hpp converts), so that
// this header needs no Eigen.
enum class EstimatorStatus : std::uint8_t {
  kOk = 0, kInitializing, kBoundViolation, kNotConverging, kSolverFailed, kRejectedFrame,
};
const char* to_string(EstimatorStatus status) noexcept;  // as nmhe::to_string

struct EstimatorInput {
  bool present = false;          // the estimator produced an estimate (ever)
  EstimatorStatus status = EstimatorStatus::kInitializing;
  std::uint64_t heartbeat = 0;   // estimate count: must advance
  double tractor_position_drms_m = kNever;
  double trailer_position_drms_m = kNever;
  bool dead_reckoning = false;
  // Arrival-cost resets so far (a prior that was not finite or not positive definite, a failed
  // QP): the window restarted from the start covariance around the last finite estimate.
  std::uint64_t prior_resets = 0;
  // Per antenna, since the estimator last accepted a fix of it: a receiver that delivers while
  // every fix is gated out as a jump gives no position either. kNever: not reported (a source
  // without it, or no fix accepted yet); then only the receiver's fix age counts.
  std::array<double, kBodies> accepted_fix_age_s{kNever, kNever};
  // The estimated pose at the newest node (local east-north frame).
  double tractor_x_m = 0.0;
  double tractor_y_m = 0.0;
  double tractor_yaw_rad = 0.0;  // theta
  double trailer_x_m = 0.0;
  double trailer_y_m = 0.0;
  double trailer_yaw_rad = 0.0;  // psi
  double trailer_slip_eta = 1.0;  // eta: the drawbar trailer's track heading is psi + eta delta_i
  double tractor_slip_mu = 1.0;   // mu: the tractor's ground speed is mu v (eq. 1)
};

struct SolverInput {
  bool present = false;          // the solver is part of the graph (it ran at least once)
  std::uint64_t heartbeat = 0;   // solve count: a new value is a new sample to judge
  contracts::SolveStatus status = contracts::SolveStatus::kSuccess;  // of the newest sample
  bool overrun = false;          // the newest sample missed its deadline
  double solve_time_s = 0.0;     // of the newest sample (reported, not judged)
};

// What the active controller commands this tick, before the supervisor's clamp.
struct ControllerCommands {
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
  double speed_setpoint_mps = 0.0;
};

struct ComponentHealthInput {
  bool present = false;              // a health sample was received for this component
  rt::ComponentHealth health;        // heartbeat is health.steps
  double newest_input_age_s = 0.0;   // age of the newest sample on its input ports
};

struct CanMessageInput {
  bool present = false;               // the driver reports this message
  double age_s = kNever;              // since its newest valid frame (kNever before the first)
  std::uint64_t counter_failures = 0;   // cumulative (repeats and skips)
  std::uint64_t checksum_failures = 0;  // cumulative
};

// What an actuator's own ECU reports about itself (hitch-can.dbc): ActuatorState in
// TractorSteerFb / TrailerSteerFb (0 off, 1 ready, 2 active, 3 holding, 4 fault) and NodeState
// in its heartbeat (3 fault). Filled from vehicle_io::CanSensorLink: measurement(...)'s
// node_reports_fault and age_s, and the heartbeat's state. present = false (the default) means
// no ECU report reaches hitch for this actuator (the first-order actuator model, or a node
// without the state signal): the actuator monitor then judges it from the measured response alone.
enum class ActuatorSlot : std::uint8_t { kTractorSteering = 0, kTrailerSteering, kSpeedValve };
inline constexpr int kActuators = 3;
const char* to_string(ActuatorSlot slot) noexcept;  // "tractor_steering", "trailer_steering", "speed_valve"

struct ActuatorNodeInput {
  bool present = false;
  bool node_reports_fault = false;  // ActuatorState 4 or 0 (off), or the heartbeat's NodeState 3
  bool holding = false;             // ActuatorState 3: it holds and brakes (no command for 200 ms)
  double age_s = kNever;            // since its newest valid feedback frame (kNever before the first)
};

struct CanInput {
  bool present = false;  // the CAN driver reports at all
  bool bus_off = false;                // bus-off, or restarted and inside its ISO 11898 wait
  bool bus_off_recovering = false;     // restarted: waiting 128 x 11 bit times to rejoin
  bool bus_off_gave_up = false;        // the driver's restart budget is spent: it stays silent
  std::uint32_t bus_off_restarts = 0;  // restarts within the driver's window
  bool error_passive = false;          // the controller is error-passive (e.g. no ACK: cut cable)
  bool link_down = false;              // the interface is down or gone (not a bus state)
  std::uint32_t refused_send_streak = 0;  // command sends refused in a row
  std::array<CanMessageInput, kMaxCanMessages> messages{};  // in config.can.messages order
};

// Operator requests: engage, resume, acknowledge and stop are true on the tick they arrive.
struct OperatorInput {
  bool engage = false;
  bool resume = false;        // leave SAFE_STOP / STOPPED when nothing holds them
  bool acknowledge = false;   // clears latched faults whose cause has gone
  bool stop = false;          // a safe stop on the operator's request
  Mode nominal_mode = Mode::kIdle;  // kCooperative / kCentralized / kDecentralized; kIdle: keep
  bool path_complete = false;       // the reference reached the path's end: stop on it
};

// The safe-stop controller's steering of the previous step (components/safe_stop, through a
// delayed connection): what the actuators were told in SAFE_STOP, which the actuator monitor
// holds the measured steering against. Absent, the stop is taken as steering straight.
struct SafeStopSteeringInput {
  bool present = false;
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
};

struct SupervisorInputs {
  std::array<GpsInput, kBodies> gps{};
  EstimatorInput estimator;
  std::array<SolverInput, kSolverSlots> solvers{};
  MeasuredSignals measured;
  ControllerCommands commands;
  std::array<double, kBodies> tracking_error_m{};  // Euclidean, estimate to path, per body
  std::array<ComponentHealthInput, kMaxComponents> components{};  // config.components order
  CanInput can;
  std::array<ActuatorNodeInput, kActuators> actuators{};  // indexed by ActuatorSlot
  OperatorInput operator_input;
  SafeStopSteeringInput safe_stop;
};

}  // namespace hitch::supervisor
