#pragma once
// The supervisor (supervisor/, docs/supervisor.md) as a runtime component, stepped every tick
// whatever a solve is doing. Everything it judges arrives on its input ports or from the
// runtime's own reports (it subscribes to events: deadline overruns and cycle slips of the
// solvers), never from another component's object:
//   tractor_fix, trailer_fix   fix ages and quality per antenna
//   estimate                   the estimator's status, uncertainty and pose; its heartbeat
//   sensors, can_status        the measured signals, the CAN messages and the ECUs' reports
//   lowlevel, nodes            the low-level loops' and the reference's heartbeats; the
//                              tractor's progress along the path (its end stops the run)
//   cooperative_tractor, cooperative_trailer, centralized, decentralized
//                              each controller's references, solve count and status
//   operator_request           engage, resume, acknowledge, stop, a nominal mode
// Outputs: `command` (what the actuator output sends; its references also drive the
// low-level loops), `mode` (which controller set runs; the controllers read it through a
// delayed connection), `status` (the supervisor's whole output), `events` and `restart`: a
// controller whose samples stopped for its period + the watchdog margin (the runtime
// releases it every control period, active or not; a late or skipped release counts as alive)
// crashed, and is restarted within the supervisor's `restart` budget (the composition applies it), its absence
// covered meanwhile by the watchdog's policy (the fallback set).
// In a tracking mode the active controllers' references go out (clamped by the supervisor);
// in SAFE_STOP and STOPPED the stop's speed profile, with the steering the safe-stop component
// (components/safe_stop) puts in after the supervisor's step. The commands stay disabled until
// the estimator has started. After configure nothing allocates.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "components/vehicle_ports/vehicle_ports.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/component.hpp"
#include "supervisor/supervisor.hpp"

namespace hitch::vehicle_supervisor {

class SupervisorComponent final : public rt::Component {
 public:
  explicit SupervisorComponent(const vehicle_ports::VehicleSetup& setup);
  ~SupervisorComponent() override;

  rt::InputPort<vehicle_ports::GpsFixSample> tractor_fix{*this, "tractor_fix"};
  rt::InputPort<vehicle_ports::GpsFixSample> trailer_fix{*this, "trailer_fix"};
  rt::InputPort<vehicle_ports::EstimateSample> estimate{*this, "estimate"};
  rt::InputPort<vehicle_ports::SensorSample> sensors{*this, "sensors"};
  rt::InputPort<vehicle_ports::CanStatusSample> can_status{*this, "can_status"};
  rt::InputPort<vehicle_ports::LowlevelSample> lowlevel{*this, "lowlevel"};
  rt::InputPort<vehicle_ports::NodesSample> nodes{*this, "nodes"};
  rt::InputPort<vehicle_ports::ReferencesSample> cooperative_tractor{*this, "cooperative_tractor"};
  rt::InputPort<vehicle_ports::ReferencesSample> cooperative_trailer{*this, "cooperative_trailer"};
  rt::InputPort<vehicle_ports::ReferencesSample> centralized{*this, "centralized"};
  rt::InputPort<vehicle_ports::ReferencesSample> decentralized{*this, "decentralized"};
  rt::InputPort<supervisor::OperatorInput> operator_request{*this, "operator_request"};
  // The safe-stop controller's steering of the previous step (a delayed connection).
  rt::InputPort<supervisor::SafeStopSteeringInput> safe_stop{*this, "safe_stop"};

  rt::OutputPort<vehicle_ports::ActuatorCommandSample> command{*this, "command"};
  rt::OutputPort<vehicle_ports::ModeSample> mode{*this, "mode"};
  rt::OutputPort<supervisor::SupervisorOutput> status{*this, "status"};
  rt::OutputPort<vehicle_ports::SupervisorEventsSample> events{*this, "events"};
  rt::OutputPort<vehicle_ports::RestartSample> restart{*this, "restart"};

  void on_graph_names(const std::vector<std::string>& names) override;

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  // The solver components whose overruns the supervisor judges, by SolverSlot and source.
  enum Source : std::uint8_t { kCoopTractor = 0, kCoopTrailer, kCentralized, kDecentralized, kEstimator, kSources };
  struct SolverTrack {
    std::uint64_t solves_seen = 0;
    std::uint64_t heartbeat = 0;
  };

  void take_runtime_events(const rt::StepContext& context) noexcept;
  void restart_crashed(std::int64_t now_ns) noexcept;
  void take_safe_stop_steering() noexcept;
  void take_controller_results() noexcept;
  void fill_inputs(std::int64_t now_ns) noexcept;
  void apply_and_command(const supervisor::SupervisorOutput& out) noexcept;
  void publish_events() noexcept;

  const vehicle_ports::VehicleSetup& setup_;
  // The controller inputs by Source (kCoopTractor .. kDecentralized).
  std::array<const rt::InputPort<vehicle_ports::ReferencesSample>*, 4> controllers_;
  std::unique_ptr<supervisor::Supervisor> supervisor_;
  supervisor::SupervisorInputs inputs_{};
  supervisor::OperatorInput pending_request_{};
  std::array<std::uint16_t, kSources> source_index_{};
  std::array<bool, kSources> source_known_{};
  std::array<bool, kSources> overran_{};           // an overrun event since the last sample judged
  std::array<bool, kSources> answered_{};          // a sample or an overrun since the last controller beat
  supervisor::ControllerSet last_tracking_set_ = supervisor::ControllerSet::kNone;
  std::array<SolverTrack, kSources> tracks_{};
  std::array<supervisor::SolverInput, supervisor::kSolverSlots> solvers_{};
  std::array<double, 6> view_{};                    // the newest finite estimated pose
  bool have_view_ = false;
  std::uint64_t estimate_updates_seen_ = 0;
  std::uint64_t estimator_late_samples_ = 0;       // reported late or busy: alive, judged as overruns
  std::uint64_t controller_heartbeat_ = 0;
  std::array<std::uint64_t, kSources> controller_samples_seen_{};
  double braking_distance_m_ = 0.0;
  bool engaged_ = false;
  bool path_complete_ = false;
  bool held_ = false;
  double references_tractor_rad_ = 0.0;
  double references_trailer_rad_ = 0.0;
  ocp::SolveStatus references_status_ = ocp::SolveStatus::kNonFiniteInput;
  bool references_valid_ = false;
  vehicle_ports::ModeSample mode_{};
  vehicle_ports::SupervisorEventsSample events_{};
  // Crash detection per controller (by Source, kCoopTractor .. kDecentralized).
  double controller_timeout_s_ = 0.3;
  std::array<std::uint64_t, vehicle_ports::kControllerComponents> alive_samples_{};
  std::array<std::int64_t, vehicle_ports::kControllerComponents> alive_since_ns_{};
  std::array<bool, vehicle_ports::kControllerComponents> alive_seen_{};
  vehicle_ports::RestartSample restart_{};
  supervisor::SafeStopSteeringInput in_safe_stop_steering_{};
};

}  // namespace hitch::vehicle_supervisor
