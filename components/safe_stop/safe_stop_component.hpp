#pragma once
// The safe-stop controller (safe_stop_controller.hpp) as a runtime component, stepped every
// tick after the supervisor, whatever a solve is doing. The supervisor decides the mode and
// the stop's speed profile; this component computes the stop's commands:
//   supervision  the supervisor's output of this tick (mode, the stop's profile, held steering)
//   estimate     the estimated tractor pose the stop steers from
//   command      the supervisor's command of this tick
// Outputs: `command`, what the actuator output sends and the low-level loops follow: the
// supervisor's command in IDLE and the tracking modes; in SAFE_STOP its steering (pure pursuit
// along the path, straight in an emergency stop) as the references, in STOPPED the steering
// the supervisor holds; and `steering`, the stop's steering for the supervisor's next step
// (the actuator monitor judges the applied command; a delayed connection). After configure
// nothing allocates.
#include <memory>

#include "components/safe_stop/safe_stop_controller.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/component.hpp"
#include "supervisor/supervisor.hpp"

namespace hitch::safe_stop {

class SafeStopComponent final : public rt::Component {
 public:
  explicit SafeStopComponent(const vehicle_ports::VehicleSetup& setup) : setup_(setup) {}

  rt::InputPort<supervisor::SupervisorOutput> supervision{*this, "supervision"};
  rt::InputPort<vehicle_ports::EstimateSample> estimate{*this, "estimate"};
  rt::InputPort<vehicle_ports::ActuatorCommandSample> command_in{*this, "command"};

  rt::OutputPort<vehicle_ports::ActuatorCommandSample> command{*this, "command"};
  rt::OutputPort<supervisor::SafeStopSteeringInput> steering{*this, "steering"};

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  const vehicle_ports::VehicleSetup& setup_;
  std::unique_ptr<SafeStopController> controller_;
  SafeStopPose pose_{};  // the newest estimated pose (zero until the estimator has started)
  bool stopping_ = false;
  supervisor::SafeStopSteeringInput steering_{};
};

}  // namespace hitch::safe_stop
