#include "supervisor/standby/standby_stop.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "contracts/dbc/signal_codec.hpp"

namespace hitch::operator_io {

namespace {

// Each of the three stop messages carries Checksum, AliveCounter, Enable and one value; the
// heartbeat Checksum, AliveCounter and NodeState.
bool bind(const can_bus::CanDatabase& database, const char* name, const char* value_signal, std::int64_t& period_ns,
          const can_bus::MessageDef*& out, std::string& error) {
  out = database.find(std::string_view(name));
  const bool is_stop = std::string_view(value_signal) != "NodeState";
  if (out == nullptr || (is_stop && out->signal_index("Enable") < 0) || out->signal_index(value_signal) < 0 ||
      out->signals.size() > 8) {
    error = std::string("standby stop: the DBC lacks ") + name + (is_stop ? " with Enable and " : " with ") + value_signal;
    return false;
  }
  if (out->sender != kStandbyNode) {
    error = std::string("standby stop: ") + name + " is sent by " + out->sender + ", not " + kStandbyNode;
    return false;
  }
  period_ns = static_cast<std::int64_t>(out->cycle_time_ms > 0 ? out->cycle_time_ms : 20) * 1000000;
  return true;
}

}  // namespace

std::vector<std::uint32_t> receive_ids(const can_bus::CanDatabase& database, const std::string& node) {
  std::vector<std::uint32_t> ids;
  for (const auto& message : database.messages) {
    const bool received = std::any_of(message.signals.begin(), message.signals.end(), [&](const can_bus::SignalDef& s) {
      return std::find(s.receivers.begin(), s.receivers.end(), node) != s.receivers.end();
    });
    if (received) ids.push_back(message.id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool StandbyStop::init(const can_bus::CanDatabase& database, std::string& error) {
  if (!bind(database, "StandbyTractorSteerCmd", "SteerAngleCmd", tractor_.period_ns, tractor_.message, error) ||
      !bind(database, "StandbyTrailerSteerCmd", "SteerAngleCmd", trailer_.period_ns, trailer_.message, error) ||
      !bind(database, "StandbySpeedValveCmd", "ValveOpeningCmd", valve_.period_ns, valve_.message, error) ||
      !bind(database, "HeartbeatStandby", "NodeState", heartbeat_.period_ns, heartbeat_.message, error)) {
    return false;
  }
  const can_bus::MessageDef* encoders = database.find(std::string_view("WheelEncoders"));
  if (encoders == nullptr || encoders->signal_index("VehicleSpeed") < 0) {
    error = "standby stop: the DBC lacks WheelEncoders with VehicleSpeed";
    return false;
  }
  encoders_.configure(*encoders, std::int64_t{encoders->timeout_ms} * 1'000'000);
  encoders_id_ = encoders->id;
  vehicle_speed_signal_ = encoders->signal_index("VehicleSpeed");
  return true;
}

bool StandbyStop::send(Output& output, double value, std::int64_t now_ns, can::CanTransport& transport) noexcept {
  if (output.message == nullptr || now_ns < output.next_ns) return false;
  output.next_ns = now_ns + output.period_ns;
  std::array<double, 8> physical{};
  for (std::size_t i = 0; i < output.message->signals.size(); ++i) {
    const std::string& name = output.message->signals[i].name;
    physical[i] = name == "Enable"                                                          ? 1.0
                  : name == "SteerAngleCmd" || name == "ValveOpeningCmd" || name == "NodeState" ? value
                                                                                            : 0.0;
  }
  can_frame frame{};
  const can_bus::EncodeStatus encoded = can_bus::encode_message(
      *output.message, std::span<const double>(physical.data(), output.message->signals.size()), output.counter, frame);
  output.counter = static_cast<std::uint8_t>((output.counter + 1) & 0x0F);
  if (encoded != can_bus::EncodeStatus::kOk || transport.send(frame) != can::CanIoStatus::kOk) {
    ++sent_.refused;
    return false;
  }
  return true;
}

void StandbyStop::step(std::int64_t now_ns, const StopCommand& hold, can::CanTransport& transport) noexcept {
  sent_.frames += send(valve_, 0.0, now_ns, transport) ? 1 : 0;
  sent_.frames += send(tractor_, hold.tractor_steer_rad, now_ns, transport) ? 1 : 0;
  sent_.frames += send(trailer_, hold.trailer_steer_rad, now_ns, transport) ? 1 : 0;
}

void StandbyStop::heartbeat(std::int64_t now_ns, can::CanTransport& transport) noexcept {
  constexpr double kOperational = 1.0;
  sent_.heartbeats += send(heartbeat_, kOperational, now_ns, transport) ? 1 : 0;
}

void StandbyStop::observe(const can_frame& frame, std::int64_t now_ns) noexcept {
  if ((frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 || (frame.can_id & CAN_SFF_MASK) != encoders_id_) {
    return;
  }
  encoders_.on_frame(frame, now_ns);
}

std::optional<double> StandbyStop::vehicle_speed_mps(std::int64_t now_ns) const noexcept {
  if (vehicle_speed_signal_ < 0 || !encoders_.has_value() || encoders_.age_ns(now_ns) >= encoders_.timeout_ns()) {
    return std::nullopt;
  }
  return encoders_.values()[static_cast<std::size_t>(vehicle_speed_signal_)];
}

}  // namespace hitch::operator_io
