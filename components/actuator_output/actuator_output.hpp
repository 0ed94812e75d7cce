#pragma once
// The actuator output as a runtime component: the supervisor's `command` (steering references
// of both steering ECUs, the hydrostat's valve opening, Enable) sent on the DBC's cycles with
// alive counter and CRC, and the controller node's heartbeat (components/vehicle_io
// CanActuatorLink). It steps every tick whatever a solve is doing; what it sent is on `sent`.
#include "components/can_sensor_input/can_sensor_input.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "framework/runtime/component.hpp"

namespace hitch::actuator_output {

class ActuatorOutput final : public rt::Component {
 public:
  explicit ActuatorOutput(const can_sensor_input::CanDevices& devices) : devices_(devices) {}
  rt::InputPort<vehicle_ports::ActuatorCommandSample> command{*this, "command"};
  rt::OutputPort<vehicle_ports::ActuatorCommandSample> sent{*this, "sent"};

  const vehicle_io::CanActuatorLink& link() const noexcept { return link_; }

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  const can_sensor_input::CanDevices& devices_;
  vehicle_io::CanActuatorLink link_;
};

}  // namespace hitch::actuator_output
