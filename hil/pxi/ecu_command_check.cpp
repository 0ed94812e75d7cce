#include "hil/pxi/ecu_command_check.hpp"

#include <cmath>
#include <span>

#include "contracts/dbc/e2e_checksum.hpp"
#include "contracts/dbc/signal_codec.hpp"

namespace hitch::hil::pxi {

bool EcuCommandCheck::configure(const can_bus::MessageDef& message, std::int64_t timeout_ns) noexcept {
  if (message.signals.size() > kMaxSignals) return false;
  message_ = &message;
  timeout_ns_ = timeout_ns;
  values_.fill(0.0);
  has_value_ = false;
  last_valid_ns_ = 0;
  last_counter_ = -1.0;
  return true;
}

bool EcuCommandCheck::accept(const can_frame& frame, std::int64_t now_ns) noexcept {
  const can_bus::MessageDef& message = *message_;
  if (frame.len != message.dlc) return false;
  const std::size_t count = message.signals.size();
  const std::span<double> decoded(decoded_.data(), count);
  can_bus::decode_signals(message, frame, decoded);
  if (message.checksum_index >= 0 &&
      decoded[static_cast<std::size_t>(message.checksum_index)] !=
          static_cast<double>(can_bus::message_checksum(message, frame))) {
    return false;
  }
  if (message.counter_index >= 0) {
    const double counter = decoded[static_cast<std::size_t>(message.counter_index)];
    // A sender that fell silent past the timeout may have restarted: any counter is its first.
    const bool fresh = has_value_ && (timeout_ns_ <= 0 || now_ns - last_valid_ns_ <= timeout_ns_);
    if (fresh && counter == last_counter_) return false;  // frozen or replayed
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(decoded[i]) || !can_bus::in_range(message.signals[i], decoded[i])) return false;
  }
  for (std::size_t i = 0; i < count; ++i) values_[i] = decoded[i];
  if (message.counter_index >= 0) last_counter_ = decoded[static_cast<std::size_t>(message.counter_index)];
  has_value_ = true;
  last_valid_ns_ = now_ns;
  return true;
}

}  // namespace hitch::hil::pxi
