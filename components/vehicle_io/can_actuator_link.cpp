#include "components/vehicle_io/can_actuator_link.hpp"

namespace hitch::vehicle_io {

std::string CanActuatorLink::configure(const can_bus::CanDatabase& database, can::CanTransport& transport,
                                       std::int64_t first_due_ns) {
  for (auto [sender, name] : {std::pair{&tractor_, "TractorSteerCmd"}, std::pair{&trailer_, "TrailerSteerCmd"},
                              std::pair{&valve_, "SpeedValveCmd"}, std::pair{&heartbeat_, "HeartbeatCtrl"}}) {
    if (auto error = sender->configure(database, name, first_due_ns); !error.empty()) return error;
  }
  tractor_angle_ = tractor_.signal("SteerAngleCmd");
  tractor_enable_ = tractor_.signal("Enable");
  trailer_angle_ = trailer_.signal("SteerAngleCmd");
  trailer_enable_ = trailer_.signal("Enable");
  valve_opening_ = valve_.signal("ValveOpeningCmd");
  valve_enable_ = valve_.signal("Enable");
  node_state_ = heartbeat_.signal("NodeState");
  if (tractor_angle_ < 0 || tractor_enable_ < 0 || trailer_angle_ < 0 || trailer_enable_ < 0 || valve_opening_ < 0 ||
      valve_enable_ < 0 || node_state_ < 0) {
    return "a command message lacks SteerAngleCmd, ValveOpeningCmd, Enable or NodeState";
  }
  transport_ = &transport;
  return {};
}

void CanActuatorLink::step(std::int64_t now_ns, const ActuatorCommands& commands, ControllerNodeState state) noexcept {
  if (transport_ == nullptr) return;
  const double enable = commands.enable ? 1.0 : 0.0;
  tractor_.set(tractor_angle_, commands.tractor_steer_rad);
  tractor_.set(tractor_enable_, enable);
  trailer_.set(trailer_angle_, commands.trailer_steer_rad);
  trailer_.set(trailer_enable_, enable);
  valve_.set(valve_opening_, commands.valve_percent);
  valve_.set(valve_enable_, enable);
  heartbeat_.set(node_state_, static_cast<double>(state));
  send_due(tractor_, now_ns);
  send_due(trailer_, now_ns);
  send_due(valve_, now_ns);
  send_due(heartbeat_, now_ns);
}

void CanActuatorLink::send_due(CyclicFrameSender& sender, std::int64_t now_ns) noexcept {
  const std::uint64_t refused = sender.counts().send_refused;
  if (sender.send_if_due(*transport_, now_ns)) {
    refused_streak_ = 0;
  } else if (sender.counts().send_refused != refused && refused_streak_ < UINT32_MAX) {
    ++refused_streak_;
  }
}

}  // namespace hitch::vehicle_io
