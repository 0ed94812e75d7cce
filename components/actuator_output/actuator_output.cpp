#include "components/actuator_output/actuator_output.hpp"

namespace hitch::actuator_output {

rt::ReturnCode ActuatorOutput::on_configure(const YAML::Node&, std::uint64_t) {
  if (devices_.database == nullptr || devices_.transport == nullptr) return rt::ReturnCode::error;
  return link_.configure(*devices_.database, *devices_.transport).empty() ? rt::ReturnCode::ok : rt::ReturnCode::error;
}

rt::ReturnCode ActuatorOutput::step(const rt::StepContext& context) noexcept {
  // Until the supervisor's first command the nodes are told to hold (Enable = 0, valve shut).
  const vehicle_ports::ActuatorCommandSample& c = command.value();
  vehicle_io::ActuatorCommands commands;
  commands.tractor_steer_rad = c.tractor_steer_rad;
  commands.trailer_steer_rad = c.trailer_steer_rad;
  commands.valve_percent = c.valve_percent;
  commands.enable = command.has_value() && c.enable;
  if (!commands.enable) commands.valve_percent = 0.0;
  link_.step(context.now_ns, commands, static_cast<vehicle_io::ControllerNodeState>(c.node_state));
  vehicle_ports::ActuatorCommandSample out = c;
  out.enable = commands.enable;
  out.valve_percent = commands.valve_percent;
  sent.write(out);
  return rt::ReturnCode::ok;
}

}  // namespace hitch::actuator_output
