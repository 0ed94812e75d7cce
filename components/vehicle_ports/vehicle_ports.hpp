#pragma once
// The samples that flow between the vehicle graph's components (deployments/*.yaml wire them).
// Each is a plain, trivially copyable struct: the runtime copies it through a port's seqlock
// and its record log, so nothing here owns memory or points into a component. Times are on
// the graph's clock (simulated in lockstep, CLOCK_MONOTONIC in real time).
#include <array>
#include <cstdint>
#include <limits>

#include "components/gps/nmea_types.hpp"
#include "components/ocp/solve_status.hpp"
#include "contracts/supervisor/mode.hpp"
#include "supervisor/supervisor.hpp"
#include "contracts/supervisor/supervisor_event.hpp"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::vehicle_ports {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// gps_receiver.fix: one antenna's newest valid fix in the local east-north frame.
struct GpsFixSample {
  bool has_fix = false;   // a valid position has arrived at least once
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
  gps::FixQuality quality = gps::FixQuality::kInvalid;  // of the newest GGA or GNS
  std::uint8_t satellites = 0;
  double hdop = kNaN;
  double sigma_m = kNaN;            // newest GST, max of the lat/lon sigma
  std::int64_t received_at_ns = 0;  // when the newest valid fix arrived
  std::uint64_t fixes = 0;          // valid fixes so far: a new one arrived when this changes
  std::uint64_t lines = 0;          // NMEA lines framed so far (accepted and rejected)

  double fix_age_s(std::int64_t now_ns) const noexcept {
    return has_fix ? static_cast<double>(now_ns - received_at_ns) * 1e-9 : kInf;
  }
};

// The four measured signals, in this order everywhere.
enum class Signal : std::uint8_t { kTractorSteering = 0, kTrailerSteering, kHitchAngle, kSpeed };
inline constexpr int kSignals = 4;

// can_sensor_input.sensors: what the CAN sensor frames said this tick.
struct SensorSample {
  // A value reaches the low-level loops once per accepted frame: fresh[s] is true in the tick
  // its frame was accepted, and value[s] is then NaN if its node reports the reading invalid.
  std::array<bool, kSignals> fresh{};
  std::array<double, kSignals> value{kNaN, kNaN, kNaN, kNaN};
  // The newest accepted value and whether it is valid now (accepted, not stale, node healthy):
  // what the estimator starts from.
  std::array<bool, kSignals> valid{};
  std::array<double, kSignals> latest{kNaN, kNaN, kNaN, kNaN};
  supervisor::MeasuredSignals measured{kNaN, kNaN, kNaN, kNaN};  // newest raw values (NaN: invalid)
  std::uint64_t polls = 0;
};

// can_sensor_input.can_status: the CAN driver's and the actuator ECUs' own reports, in the
// supervisor's form (the four feedback messages in Signal order).
struct CanStatusSample {
  supervisor::CanInput can{};
  std::array<supervisor::ActuatorNodeInput, supervisor::kActuators> actuators{};
};

// lowlevel.state: the low-level loops' view of the measurements, and every screened sample
// of the last kWindowCapacity ticks (a record slot holds 1 KiB) (the estimator averages those since its previous step).
inline constexpr int kWindowCapacity = 16;
struct ScreenedSample {
  std::array<bool, kSignals> has{};
  std::array<double, kSignals> value{};
};
struct LowlevelSample {
  std::uint64_t samples = 0;  // screened samples so far; entry (samples - 1) % capacity is the newest
  std::array<ScreenedSample, kWindowCapacity> window{};
  double measured_tractor_steering_rad = 0.0;  // newest accepted
  double measured_trailer_steering_rad = 0.0;
  double filtered_speed_mps = 0.0;             // low-pass of the accepted wheel speed
  bool has_speed = false;                      // a speed was accepted at least once
  // The PI steering loops' and the speed cascade's outputs for the steering references.
  double tractor_steering_cmd_rad = 0.0;
  double trailer_steering_cmd_rad = 0.0;
  double valve_voltage_v = 0.0;
  std::array<std::uint64_t, kSignals> rejected{};  // screened out, per signal, so far
  std::array<std::uint64_t, kSignals> missing{};   // absent, per signal, so far
};

// estimator.estimate: the NMHE's newest estimate.
struct EstimateSample {
  bool started = false;
  std::uint64_t updates = 0;   // estimates produced (the heartbeat)
  supervisor::EstimatorStatus status = supervisor::EstimatorStatus::kInitializing;  // nmhe::NmheStatus's mirror
  std::array<double, 9> state{};    // x_t, y_t, theta, x_i, y_i, psi, mu, kappa, eta
  std::array<double, 9> std_dev{};
  double tractor_position_drms_m = kInf;
  double trailer_position_drms_m = kInf;
  double tractor_fix_age_s = kInf;  // since the estimator accepted a fix of this antenna
  double trailer_fix_age_s = kInf;
  bool dead_reckoning = false;
  bool gps_outlier_rejected = false;         // this update rejected a fix as a jump
  std::array<bool, 2> jump_rejected{};       // which antenna's fix it was
  std::uint64_t rejected_total = 0;
  std::uint64_t prior_resets = 0;  // arrival-cost resets so far (a prior not usable, a failed QP)
  double solve_time_s = 0.0;  // of the newest update, on the wall clock (statistics only)
};

// reference.nodes: the reference of every shooting node for the next control sample, with the
// state and signals the controllers start from (one latch gives a consistent sample).
inline constexpr int kMaxNodes = 16;
struct NodeRef {
  double tractor_x_m = 0.0, tractor_y_m = 0.0, tractor_yaw_rad = 0.0;
  double trailer_x_m = 0.0, trailer_y_m = 0.0, trailer_yaw_rad = 0.0;
};
struct NodesSample {
  bool valid = false;           // the estimator has started and the reference found the path
  std::uint64_t sample = 0;     // control samples so far
  std::uint8_t status = 0;      // reference::ReferenceStatus
  int nodes = 0;                // horizon + 1
  std::array<NodeRef, kMaxNodes> node{};
  // Held over the horizon (eq. 1 takes v and beta as exogenous signals).
  double speed_mps = 0.0;
  double hitch_angle_rad = 0.0;
  double mu = 1.0, kappa = 1.0, eta = 1.0;
  std::array<double, 6> x0{};   // the estimated pose the solve starts from
  double measured_tractor_steering_rad = 0.0;
  double measured_trailer_steering_rad = 0.0;
  double tractor_progress_m = 0.0;  // s of the tractor's closest path point
};

// A controller's planned steering of one body, one entry per interval, the first applied now.
inline constexpr int kMaxPlan = 16;
struct PlanSample {
  bool valid = false;
  int steps = 0;
  std::int64_t reset_ns = 0;       // when the planner was last (re)started
  std::array<double, kMaxPlan> steering_rad{};
};

// Each controller's result: the steering references of the bodies it controls.
enum : std::uint8_t { kControlsTractor = 1, kControlsTrailer = 2 };
struct ReferencesSample {
  std::uint8_t bodies = 0;          // kControlsTractor | kControlsTrailer
  bool active = false;              // the supervisor's mode runs this controller
  std::uint64_t samples = 0;        // control samples stepped so far, solved or not (the heartbeat)
  std::uint64_t solves = 0;         // solves so far
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;
  double tractor_rad = 0.0;
  double trailer_rad = 0.0;
  double shifted_tractor_rad = 0.0;  // the plan's inputs for the next sample (the deadline fallback)
  double shifted_trailer_rad = 0.0;
  double solve_time_s = 0.0;        // of the newest solve, on the wall clock (statistics only)
};

// supervisor.restart: the controller components the supervisor found crashed (their samples
// stopped) and restarts, within the supervisor's `restart` budget; the composition applies a request when its
// count moves (the runtime's lifecycle: activate a stopped component, recover a failed one).
inline constexpr int kControllerComponents = 4;
inline constexpr const char* kControllerComponentNames[kControllerComponents] = {
    "cooperative_tractor", "cooperative_trailer", "centralized", "decentralized"};
struct RestartSample {
  std::array<std::uint64_t, kControllerComponents> requests{};  // restarts requested so far, by component
};

// supervisor.mode: what the supervisor runs (the controllers read it, delayed by one tick).
struct ModeSample {
  supervisor::Mode mode = supervisor::Mode::kIdle;
  supervisor::ControllerSet controllers = supervisor::ControllerSet::kNone;
  std::uint64_t changes = 0;
};

// supervisor.command: what goes to the actuators, and why.
struct ActuatorCommandSample {
  double tractor_steer_rad = 0.0;
  double trailer_steer_rad = 0.0;
  double valve_percent = 0.0;
  double speed_setpoint_mps = 0.0;
  bool enable = false;           // 0: the nodes hold and brake
  std::uint8_t node_state = 0;   // vehicle_io::ControllerNodeState
  bool references_valid = false; // a controller (or the safe stop) gave finite steering references
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;  // of the references sent
  double reference_tractor_rad = 0.0;  // the steering references before the supervisor's clamp
  double reference_trailer_rad = 0.0;
};

// supervisor.events: the supervisor's events of this step.
inline constexpr int kEventsPerStep = 8;
struct SupervisorEventsSample {
  int count = 0;
  std::uint64_t dropped = 0;  // more than kEventsPerStep in one step (cumulative)
  std::array<supervisor::SupervisorEvent, kEventsPerStep> events{};
};

}  // namespace hitch::vehicle_ports
