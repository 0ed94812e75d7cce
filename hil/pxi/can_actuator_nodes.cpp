#include "hil/pxi/can_actuator_nodes.hpp"

namespace hitch::hil::pxi {
namespace {

struct NodeNames {
  const char* command;
  const char* value;
  const char* heartbeat;
  const char* standby;
};

constexpr std::array<NodeNames, 3> kNames{{
    {"TractorSteerCmd", "SteerAngleCmd", "HeartbeatTractorSteer", "StandbyTractorSteerCmd"},
    {"TrailerSteerCmd", "SteerAngleCmd", "HeartbeatTrailerSteer", "StandbyTrailerSteerCmd"},
    {"SpeedValveCmd", "ValveOpeningCmd", "HeartbeatSpeedValve", "StandbySpeedValveCmd"},
}};

}  // namespace

std::string CanActuatorNodes::configure(const can_bus::CanDatabase& database, const ActuatorNodeTransports& transports) {
  can::CanTransport* t[3] = {transports.tractor_steer, transports.trailer_steer, transports.speed_valve};
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Node& node = nodes_[i];
    if (t[i] == nullptr) return std::string(kNames[i].command) + ": no transport";
    const auto* message = database.find(kNames[i].command);
    if (message == nullptr) return std::string("the DBC has no message ") + kNames[i].command;
    node.value_signal = message->signal_index(kNames[i].value);
    node.enable_signal = message->signal_index("Enable");
    if (node.value_signal < 0 || node.enable_signal < 0) return std::string(kNames[i].command) + " lacks its signals";
    if (message->timeout_ms == 0) return std::string(kNames[i].command) + " has no HitchTimeoutMs";
    if (!node.receiver.configure(*message, std::int64_t{message->timeout_ms} * 1'000'000)) {
      return std::string(kNames[i].command) + " has more signals than a frame carries";
    }
    node.command_id = message->id;
    const auto* standby = database.find(kNames[i].standby);
    if (standby == nullptr) return std::string("the DBC has no message ") + kNames[i].standby;
    if (standby->signal_index(kNames[i].value) != node.value_signal || standby->signal_index("Enable") != node.enable_signal ||
        standby->timeout_ms == 0) {
      return std::string(kNames[i].standby) + " does not carry " + kNames[i].command + "'s signals and a timeout";
    }
    if (!node.standby.configure(*standby, std::int64_t{standby->timeout_ms} * 1'000'000)) {
      return std::string(kNames[i].standby) + " has more signals than a frame carries";
    }
    node.standby_id = standby->id;
    node.following_standby = false;
    if (auto error = node.heartbeat.configure(database, kNames[i].heartbeat); !error.empty()) return error;
    node.node_state_signal = node.heartbeat.signal("NodeState");
    node.transport = t[i];
    node.state = ActuatorState::kReady;
    node.counts = ActuatorNodeCounts{};
    node.counts.hold_since_ns = 0;
  }
  return {};
}

void CanActuatorNodes::receive(Node& node, std::int64_t now_ns) noexcept {
  can::CanReceived received;
  for (int n = 0; n < 256; ++n) {
    const can::CanIoStatus status = node.transport->receive(received);
    if (status == can::CanIoStatus::kWouldBlock || status == can::CanIoStatus::kClosed ||
        status == can::CanIoStatus::kIoError) {
      return;
    }
    if (status != can::CanIoStatus::kOk) continue;  // error frames: the ECU carries on
    const can_frame& f = received.frame;
    if ((f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) continue;
    const std::uint32_t id = f.can_id & CAN_SFF_MASK;
    if (id == node.standby_id) {
      if (node.standby.accept(f, now_ns)) {
        ++node.counts.standby_accepted;
      } else {
        ++node.counts.standby_rejected;
      }
      continue;
    }
    if (id != node.command_id) continue;  // another node's traffic
    if (node.receiver.accept(f, now_ns)) {
      ++node.counts.commands_accepted;
    } else {
      ++node.counts.commands_rejected;
    }
  }
}

double CanActuatorNodes::decide(Node& node, std::int64_t now_ns, double actual) noexcept {
  // "No valid command for 200 ms": age >= timeout holds.
  const auto enabled_by = [&](const EcuCommandCheck& r) {
    return r.has_value() && r.age_ns(now_ns) < r.timeout_ns() && r.value(node.enable_signal) > 0.5;
  };
  // The standby supervisor's stop first: it is only sent when the controller is lost or the
  // operator stopped the vehicle.
  node.following_standby = enabled_by(node.standby);
  const auto& r = node.following_standby ? node.standby : node.receiver;
  const bool enabled = node.following_standby || enabled_by(node.receiver);
  if (node.following_standby) ++node.counts.standby_ticks;
  if (enabled) {
    node.state = ActuatorState::kActive;
    node.counts.hold_since_ns = -1;
    return r.value(node.value_signal);
  }
  if (node.state == ActuatorState::kActive) {
    node.state = ActuatorState::kHolding;
    node.held_value = actual;
    node.counts.hold_since_ns = now_ns;
    ++node.counts.holds;
  } else if (node.state == ActuatorState::kReady || node.state == ActuatorState::kFault) {
    node.held_value = actual;
  }
  return node.held_value;
}

PlantInputs CanActuatorNodes::tick(std::int64_t now_ns, TractorTrailerPlant& plant) noexcept {
  for (Node& node : nodes_) receive(node, now_ns);
  PlantInputs inputs;
  Node& tractor = nodes_[index(ActuatorNode::kTractorSteer)];
  Node& trailer = nodes_[index(ActuatorNode::kTrailerSteer)];
  Node& valve = nodes_[index(ActuatorNode::kSpeedValve)];
  inputs.tractor_steer_ref_rad = decide(tractor, now_ns, plant.state().delta_t_rad);
  inputs.trailer_steer_ref_rad = decide(trailer, now_ns, plant.state().delta_i_rad);
  const double valve_percent = decide(valve, now_ns, 0.0);
  // Holding or never commanded, the speed valve closes and brakes.
  inputs.valve_percent = valve.state == ActuatorState::kActive ? valve_percent : 0.0;
  inputs.brake = valve.state != ActuatorState::kActive;
  for (ActuatorNode axis : {ActuatorNode::kTractorSteer, ActuatorNode::kTrailerSteer}) {
    Node& node = nodes_[index(axis)];
    plant.set_actuator_stuck(axis == ActuatorNode::kTractorSteer, node.stuck);
    if (node.stuck) node.state = ActuatorState::kFault;
  }
  for (Node& node : nodes_) {
    // NodeState: 1 operational, 2 degraded while holding, 3 fault.
    const double node_state = node.state == ActuatorState::kFault     ? 3.0
                              : node.state == ActuatorState::kHolding ? 2.0
                                                                      : 1.0;
    node.heartbeat.set(node.node_state_signal, node_state);
    node.heartbeat.send_if_due(*node.transport, now_ns);
  }
  return inputs;
}

}  // namespace hitch::hil::pxi
