#pragma once
// The vehicle's control loop without the HIL (issue 7 item 2, docs/pxi.md "The call
// sequence"): it owns the I/O links (two RTK receivers over serial lines, the CAN sensor and
// actuator links), the control stack and the supervisor. One tick every 10 ms:
//   poll_inputs            read the serial lines and the CAN bus;
//   estimator_step         the 100 Hz low-level loops' sample, the NMHE when new fixes came;
//   control_step           one NMPC sample (every 20th tick in tick(): 5 Hz, paper section 4);
//   supervise_and_actuate  the supervisor's inputs from what the links and the stack report,
//                          its output applied, the commands sent on their CAN cycle.
// tick() calls them in this order; a runtime graph may schedule them separately.
//
// Nothing the supervisor reads comes from outside the links and the stack. The only other
// input is LoopHooks, through which a lockstep HIL makes a component's step take simulated
// time or makes it crash (the scenario's solver_overrun and component_crash); on the vehicle
// the hooks are null. After create() no call allocates, locks or throws.
//
// The supervisor is engaged in its nominal mode on the first tick. Until the first fixes of
// both antennas and a valid hitch angle have arrived the stack is not started and the
// commands go out with Enable = 0 (the actuator nodes hold and brake).
//
// Operator requests (engage, resume, acknowledge, stop, a nominal mode) come in through
// request(): they are kept and handed to the supervisor once, at the next supervise phase.
// request() is a plain copy, safe on the real-time thread; it must be called from the thread
// that runs the phases (the vehicle graph crosses from its command gateway by a port).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "components/can_bus/can_database.hpp"
#include "components/control_stack/control_stack.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "components/vehicle_io/gps_link.hpp"
#include "framework/can/can_transport.hpp"
#include "supervisor/supervisor.hpp"

namespace hitch::vehicle {

// The loop's components, in the order of hil::GraphComponent (the scenario's names).
enum class LoopComponent : std::uint8_t { kEstimator = 0, kReference, kTractor, kTrailer, kCentralized, kLowlevel };
inline constexpr int kLoopComponents = 6;

// What a lockstep HIL injects. Both default to "nothing": the vehicle passes no hooks.
class LoopHooks {
 public:
  virtual ~LoopHooks() = default;
  // Simulated execution time of the component's step this tick, in ms.
  virtual double extra_solve_ms(LoopComponent component) const noexcept = 0;
  virtual bool crashed(LoopComponent component) const noexcept = 0;
};

struct VehicleLoopConfig {
  control_stack::ControlStackConfig stack{};
  supervisor::SupervisorConfig supervisor{};  // see default_supervisor_config()
  double planned_speed_mps = 1.0;
  double speed_at_full_valve_mps = 2.5;  // the hydrostat's speed at 100 % valve (feed-forward)
  // Deadline budgets: NMPC 100 ms of its 200 ms period, estimator 25 ms of 50 ms. A step over
  // its budget is discarded (the stack's overrun path; the estimate left as it was).
  double solver_deadline_ms = 100.0;
  double estimator_deadline_ms = 25.0;
  int control_every_ticks = 20;  // tick(): one control sample per 20 ticks of 10 ms
  vehicle_io::GpsLinkConfig gps{};
  const ocp::SolverClock* timing_clock = nullptr;  // wall-clock solve times, statistics only
};

// The supervisor for this loop: nominal mode and speed, a corridor, the health components
// (estimator, reference, controller, lowlevel) and the four received CAN messages.
supervisor::SupervisorConfig default_supervisor_config(supervisor::Mode nominal_mode, double planned_speed_mps,
                                                       double corridor_m);

// What the latest tick did, for a trace and statistics.
struct TickReport {
  std::int64_t now_ns = 0;
  control_stack::SensorChannels channels{};       // the samples the stack received this tick
  supervisor::MeasuredSignals measured{};          // newest raw values (NaN when invalid)
  bool estimator_updated = false;
  bool estimator_missed_deadline = false;
  std::int64_t estimator_wall_ns = 0;              // timing_clock, 0 without one
  bool control_ran = false;                        // a control sample was due this tick
  bool solved = false;                             // a solve ran (not held references)
  std::array<bool, kLoopComponents> missed_deadline{};
  double simulated_solve_ms = 0.0;
  control_stack::ControlSample control{};
  vehicle_io::ActuatorCommands sent{};             // what went to the actuator link
};

// Folds a later request into a pending one: the flags add up, a later nominal mode (not kIdle)
// replaces an earlier one. path_complete is the loop's own and is not merged.
void merge_request(supervisor::OperatorInput& pending, const supervisor::OperatorInput& later) noexcept;

class VehicleLoop {
 public:
  // database must outlive the loop, and so must transport and path. Null with error set.
  static std::unique_ptr<VehicleLoop> create(const reference::Path& path, const VehicleLoopConfig& config,
                                             const can_bus::CanDatabase& database, can::CanTransport& transport,
                                             std::string& error);

  void set_hooks(const LoopHooks* hooks) noexcept { hooks_ = hooks; }

  void poll_inputs(std::int64_t now_ns) noexcept;
  // Lockstep: the serial lines are read up to the line counts the HIL wrote (GpsLink::poll_lockstep).
  void poll_inputs_lockstep(std::int64_t now_ns, std::uint64_t tractor_lines, std::uint64_t trailer_lines) noexcept;
  void estimator_step(std::int64_t now_ns) noexcept;
  void control_step(std::int64_t now_ns) noexcept;
  void supervise_and_actuate(std::int64_t now_ns) noexcept;

  // An operator request, applied at the next supervise_and_actuate (docs/supervisor.md says
  // what the supervisor does with each). Several before one supervise phase are merged.
  void request(const supervisor::OperatorInput& operator_request) noexcept;

  void tick(std::int64_t now_ns) noexcept;
  void tick_lockstep(std::int64_t now_ns, std::uint64_t tractor_lines, std::uint64_t trailer_lines) noexcept;

  bool started() const noexcept { return started_; }
  bool path_complete() const noexcept { return path_complete_; }
  const TickReport& report() const noexcept { return report_; }
  const control_stack::ControlStack& stack() const noexcept { return *stack_; }
  const supervisor::SupervisorOutput& output() const noexcept { return output_; }
  const supervisor::SupervisorInputs& supervisor_inputs() const noexcept { return inputs_; }
  supervisor::Supervisor& supervisor() noexcept { return *supervisor_; }
  const vehicle_io::GpsLink& gps() const noexcept { return gps_; }
  const vehicle_io::CanSensorLink& sensors() const noexcept { return sensors_; }
  const vehicle_io::CanActuatorLink& actuators() const noexcept { return actuators_; }

 private:
  VehicleLoop() = default;
  void begin_tick(std::int64_t now_ns) noexcept;
  void try_start(std::int64_t now_ns) noexcept;
  void fill_inputs(std::int64_t now_ns) noexcept;
  void apply(const supervisor::SupervisorOutput& out) noexcept;
  double extra_ms(LoopComponent c) const noexcept { return hooks_ ? hooks_->extra_solve_ms(c) : 0.0; }
  bool crashed(LoopComponent c) const noexcept { return hooks_ && hooks_->crashed(c); }

  const reference::Path* path_ = nullptr;
  VehicleLoopConfig config_{};
  const LoopHooks* hooks_ = nullptr;
  vehicle_io::GpsLink gps_;
  vehicle_io::CanSensorLink sensors_;
  vehicle_io::CanActuatorLink actuators_;
  std::unique_ptr<control_stack::ControlStack> stack_;
  std::unique_ptr<supervisor::Supervisor> supervisor_;
  supervisor::SupervisorInputs inputs_{};
  supervisor::OperatorInput pending_request_{};
  supervisor::SupervisorOutput output_{};
  TickReport report_{};
  std::array<std::uint32_t, vehicle_io::kMeasuredSignalCount> can_ids_{};
  std::array<std::uint32_t, supervisor::kActuators> heartbeat_ids_{};
  std::array<std::uint64_t, vehicle_io::kMeasuredSignalCount> accepted_seen_{};
  std::array<std::uint64_t, 2> fixes_seen_{};
  std::array<std::uint64_t, 4> heartbeats_{};  // estimator, reference, controller, lowlevel
  std::array<supervisor::SolverInput, supervisor::kSolverSlots> solvers_{};
  std::array<bool, 2> jump_rejected_{};
  std::int64_t last_estimator_ns_ = 0;
  std::int64_t pending_dt_ns_ = 0;
  std::uint64_t ticks_ = 0;
  bool started_ = false;
  bool engaged_ = false;
  bool path_complete_ = false;
  double braking_distance_m_ = 0.0;
  double speed_setpoint_mps_ = 0.0;
};

}  // namespace hitch::vehicle
