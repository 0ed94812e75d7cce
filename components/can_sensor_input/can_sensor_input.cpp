#include "components/can_sensor_input/can_sensor_input.hpp"

#include <limits>

namespace hitch::can_sensor_input {
namespace {

using vehicle_ports::kNaN;

// The received messages the supervisor watches, in Signal order, and the actuators' heartbeats
// in ActuatorSlot order (schemas/hitch.dbc).
constexpr const char* kFeedbackMessages[vehicle_ports::kSignals] = {"TractorSteerFb", "TrailerSteerFb", "HitchAngle",
                                                                    "WheelEncoders"};
constexpr const char* kActuatorHeartbeats[supervisor::kActuators] = {"HeartbeatTractorSteer", "HeartbeatTrailerSteer",
                                                                     "HeartbeatSpeedValve"};
// NodeState 3 in a heartbeat: the node reports a fault; ActuatorState 0 off, 3 holding, 4 fault.
constexpr double kNodeFault = 3.0;
constexpr double kNodeHolding = 2.0;
constexpr double kActuatorOff = 0.0;
constexpr double kActuatorHolding = 3.0;

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

rt::ReturnCode CanSensorInput::on_configure(const YAML::Node&, std::uint64_t) {
  if (devices_.database == nullptr || devices_.transport == nullptr) return rt::ReturnCode::error;
  const can_bus::CanDatabase& database = *devices_.database;
  if (!link_.configure(database, *devices_.transport).empty()) return rt::ReturnCode::error;
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    const auto* message = database.find(kFeedbackMessages[s]);
    if (message == nullptr) return rt::ReturnCode::error;
    feedback_ids_[s] = message->id;
    if (s < 2) actuator_state_signal_[s] = message->signal_index("ActuatorState");
  }
  for (std::size_t a = 0; a < supervisor::kActuators; ++a) {
    const auto* message = database.find(kActuatorHeartbeats[a]);
    if (message == nullptr) return rt::ReturnCode::error;
    heartbeat_ids_[a] = message->id;
    node_state_signal_[a] = message->signal_index("NodeState");
  }
  return rt::ReturnCode::ok;
}

// The value of a signal in a message's newest accepted frame (NaN if none).
double CanSensorInput::latest(std::uint32_t id, int signal) const noexcept {
  const auto* r = link_.receivers().find(id);
  if (r == nullptr || !r->has_value() || signal < 0) return kNaN;
  return r->values()[static_cast<std::size_t>(signal)];
}

rt::ReturnCode CanSensorInput::step(const rt::StepContext& context) noexcept {
  const std::int64_t now_ns = context.now_ns;
  link_.poll(now_ns);
  ++sample_.polls;
  // A steering node reports ActuatorState 4 both for an invalid angle sensor and for a stuck
  // cylinder; only the latter also sets NodeState 3 in its heartbeat, and then the angle is
  // still measured.
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    const auto m = link_.measurement(static_cast<vehicle_io::MeasuredSignal>(s), now_ns);
    sample_.valid[s] = m.valid;
    sample_.latest[s] = m.value;
    sample_.fresh[s] = m.accepted != accepted_seen_[s];
    if (!sample_.fresh[s]) continue;
    accepted_seen_[s] = m.accepted;
    const bool actuator_fault = s < 2 && latest(heartbeat_ids_[s], node_state_signal_[s]) == kNodeFault;
    sample_.value[s] = m.node_reports_fault && !actuator_fault ? kNaN : m.value;
  }
  auto& measured = sample_.measured;
  double* raw[vehicle_ports::kSignals] = {&measured.tractor_steering_rad, &measured.trailer_steering_rad,
                                          &measured.hitch_angle_rad, &measured.speed_mps};
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    if (sample_.fresh[s]) *raw[s] = sample_.value[s];
  }
  sensors.write(sample_);
  fill_status(now_ns);
  can_status.write(status_);
  return rt::ReturnCode::ok;
}

void CanSensorInput::fill_status(std::int64_t now_ns) noexcept {
  const auto& receivers = link_.receivers();
  auto& can = status_.can;
  can.present = true;
  can.bus_off = link_.bus_state() == can::CanBusState::kBusOff;
  // The driver's bus-off recovery (framework/can RecoveringCanTransport), when it runs one.
  const can::CanLinkStatus link = link_.link_status();
  can.bus_off_recovering = link.has_recovery && link.recovery.state == can::CanControllerState::kRecovering;
  can.bus_off_gave_up = link.has_recovery && link.recovery.gave_up;
  can.bus_off_restarts = link.has_recovery ? link.recovery.restarts_in_window : 0;
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    const auto* r = receivers.find(feedback_ids_[s]);
    auto& message = can.messages[s];
    message.present = r != nullptr;
    if (r == nullptr) continue;
    message.age_s = r->has_value() ? seconds(r->age_ns(now_ns)) : supervisor::kNever;
    message.checksum_failures = r->faults().bad_checksum;
    message.counter_failures = r->faults().counter_repeat + r->faults().counter_skip;
  }
  for (std::size_t a = 0; a < supervisor::kActuators; ++a) {
    auto& actuator = status_.actuators[a];
    const double node_state = latest(heartbeat_ids_[a], node_state_signal_[a]);
    actuator.present = true;
    if (a < 2) {
      const auto m = link_.measurement(static_cast<vehicle_io::MeasuredSignal>(a), now_ns);
      const double state = latest(feedback_ids_[a], actuator_state_signal_[a]);
      actuator.node_reports_fault = node_state == kNodeFault || state == kActuatorOff;
      actuator.holding = state == kActuatorHolding;
      actuator.age_s = m.age_s;
    } else {
      const auto* r = receivers.find(heartbeat_ids_[a]);
      actuator.node_reports_fault = node_state == kNodeFault;
      actuator.holding = node_state == kNodeHolding;
      actuator.age_s = r && r->has_value() ? seconds(r->age_ns(now_ns)) : supervisor::kNever;
    }
  }
}

}  // namespace hitch::can_sensor_input
