#include "supervisor/standby/standby_stop.hpp"

#include <array>
#include <string>

#include "components/can_bus/signal_codec.hpp"

namespace hitch::operator_io {

namespace {

// Each of the three command messages carries Checksum, AliveCounter, Enable and one value.
bool bind(const can_bus::CanDatabase& database, const char* name, const char* value_signal, std::int64_t& period_ns,
          const can_bus::MessageDef*& out, std::string& error) {
  out = database.find(std::string_view(name));
  if (out == nullptr || out->signal_index("Enable") < 0 || out->signal_index(value_signal) < 0 || out->signals.size() > 8) {
    error = std::string("standby stop: the DBC lacks ") + name + " with Enable and " + value_signal;
    return false;
  }
  period_ns = static_cast<std::int64_t>(out->cycle_time_ms > 0 ? out->cycle_time_ms : 20) * 1000000;
  return true;
}

}  // namespace

bool StandbyStop::init(const can_bus::CanDatabase& database, std::string& error) {
  return bind(database, "TractorSteerCmd", "SteerAngleCmd", tractor_.period_ns, tractor_.message, error) &&
         bind(database, "TrailerSteerCmd", "SteerAngleCmd", trailer_.period_ns, trailer_.message, error) &&
         bind(database, "SpeedValveCmd", "ValveOpeningCmd", valve_.period_ns, valve_.message, error);
}

void StandbyStop::send(Output& output, double value, std::int64_t now_ns, can::CanTransport& transport) noexcept {
  if (output.message == nullptr || now_ns < output.next_ns) return;
  output.next_ns = now_ns + output.period_ns;
  std::array<double, 8> physical{};
  for (std::size_t i = 0; i < output.message->signals.size(); ++i) {
    const std::string& name = output.message->signals[i].name;
    physical[i] = name == "Enable" ? 1.0 : name == "SteerAngleCmd" || name == "ValveOpeningCmd" ? value : 0.0;
  }
  can_frame frame{};
  const can_bus::EncodeStatus encoded = can_bus::encode_message(
      *output.message, std::span<const double>(physical.data(), output.message->signals.size()), output.counter, frame);
  output.counter = static_cast<std::uint8_t>((output.counter + 1) & 0x0F);
  if (encoded != can_bus::EncodeStatus::kOk || transport.send(frame) != can::CanIoStatus::kOk) {
    ++sent_.refused;
    return;
  }
  ++sent_.frames;
}

void StandbyStop::step(std::int64_t now_ns, const StopCommand& hold, can::CanTransport& transport) noexcept {
  send(valve_, 0.0, now_ns, transport);
  send(tractor_, hold.tractor_steer_rad, now_ns, transport);
  send(trailer_, hold.trailer_steer_rad, now_ns, transport);
}

}  // namespace hitch::operator_io
