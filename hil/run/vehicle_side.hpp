#pragma once
// The vehicle side of a HIL run: the control stack and the supervisor, and what hitch itself
// knows (the fixes and readings it received, their ages, its own solver statuses, heartbeats
// and CAN counters). Everything the supervisor reads is built here from that, never from the
// plant's truth; the supervisor's output is applied here (mode -> controller set, safe stop ->
// the stack's held references and speed setpoint, STOPPED -> speed 0 with the steering held).
//
// Lockstep execution time: a solve counts as taking `extra_ms` of simulated time (the
// scenario's solver_overrun); over its deadline budget the result is discarded. Budgets:
// NMPC 100 ms of its 200 ms control period (the rest is for estimation, the exchange and the
// low-level loops), estimator 25 ms of its 50 ms period. A discarded NMPC solve takes the
// stack's deadline-miss path (the previous plan shifted); a discarded estimator update leaves
// the estimate as it was and the next update spans both periods. Wall-clock solve times are
// measured for the statistics only.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/control_stack/control_stack.hpp"
#include "hil/run/fault_injector.hpp"
#include "hil/scenario/scenario.hpp"
#include "supervisor/supervisor.hpp"

namespace hitch::hil {

inline constexpr double kSolverDeadlineMs = 100.0;
inline constexpr double kEstimatorDeadlineMs = 25.0;

// The supervisor's configuration for a scenario: nominal mode from `controller`, the health
// components and CAN messages the HIL delivers, then the scenario's `supervisor.config`.
supervisor::SupervisorConfig supervisor_config_for(const Scenario& scenario);

// Health components in the order of SupervisorConfig::health.components.
enum class HealthSlot : std::uint8_t { kEstimator = 0, kReference, kController, kLowlevel };
inline constexpr int kHealthSlots = 4;

struct ControlTickResult {
  bool solved = false;  // a solve ran this sample (its wall time is in the stack's controllers)
  std::array<bool, kGraphComponents> missed_deadline{};
  double simulated_solve_ms = 0.0;
  control_stack::ControlSample sample;
};

class VehicleSide {
 public:
  static std::unique_ptr<VehicleSide> create(const reference::Path& path, const Scenario& scenario,
                                             std::string& error);

  // 100 Hz: the sensor frames that arrived; returns the low-level loops' commands (nullopt if
  // the low-level component has crashed: nothing new is sent).
  std::optional<control_stack::SteeringCommands> sense(const SensorDelivery& delivery, bool lowlevel_crashed);
  // 20 Hz: the period's fixes; false when no estimator update happened.
  bool gps(double t_s, const GpsDelivery& delivery, double extra_ms, bool crashed, double dt_s);
  // 5 Hz: one control sample in the tracking modes.
  ControlTickResult control(const FaultInjector& faults);
  // Every tick: the supervisor's step and its output applied; returns the commands sent.
  ActuatorCommand supervise(double t_s, const CanCounters& can);

  const control_stack::ControlStack& stack() const noexcept { return *stack_; }
  const supervisor::SupervisorOutput& output() const noexcept { return output_; }
  supervisor::Supervisor& supervisor() noexcept { return *supervisor_; }
  bool started() const noexcept { return started_; }
  bool path_complete() const noexcept { return path_complete_; }

 private:
  VehicleSide() = default;
  void fill_inputs(double t_s, const CanCounters& can);
  void apply(const supervisor::SupervisorOutput& out);

  const reference::Path* path_ = nullptr;
  const Scenario* scenario_ = nullptr;
  std::unique_ptr<control_stack::ControlStack> stack_;
  std::unique_ptr<supervisor::Supervisor> supervisor_;
  supervisor::SupervisorInputs inputs_{};
  supervisor::SupervisorOutput output_{};
  control_stack::SensorChannels last_channels_{};
  control_stack::SteeringCommands loop_commands_{};
  std::array<double, 2> last_fix_s_{-1.0, -1.0};
  std::array<::hitch::gps::FixQuality, 2> last_quality_{::hitch::gps::FixQuality::kInvalid, ::hitch::gps::FixQuality::kInvalid};
  std::array<std::uint64_t, kHealthSlots> heartbeats_{};
  std::array<supervisor::SolverInput, supervisor::kSolverSlots> solvers_{};
  std::array<bool, 2> jump_rejected_{false, false};  // per antenna: its fix of the last tick was gated out
  bool started_ = false;
  bool engaged_ = false;
  bool path_complete_ = false;
  double braking_distance_m_ = 0.0;
  double speed_setpoint_mps_ = 0.0;
  double pending_dt_s_ = 0.0;  // since the last estimator update
};

}  // namespace hitch::hil
