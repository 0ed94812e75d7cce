#pragma once
// How an emulated actuator ECU checks a command frame before it acts on it: the DBC's length,
// the E2E checksum, the alive counter (a repeat is refused; a gap is accepted, frames were
// lost; after the timeout the counter resynchronises) and every signal inside its DBC range.
// The HIL's own code beside the vehicle's receivers (components/can_bus), so that a bug in the
// vehicle's receive path shows up against it; both read the DBC through contracts/dbc. Time
// is the caller's. No allocation after configure().
#include <linux/can.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "contracts/dbc/can_database.hpp"

namespace hitch::hil::pxi {

class EcuCommandCheck {
 public:
  // A CAN payload of 8 bytes carries at most 64 signals.
  static constexpr std::size_t kMaxSignals = 64;

  // message must outlive the check. False if the message has more signals than a frame holds.
  bool configure(const can_bus::MessageDef& message, std::int64_t timeout_ns) noexcept;

  // True when the frame (of this message's id) passed every check; its values are kept.
  bool accept(const can_frame& frame, std::int64_t now_ns) noexcept;

  bool has_value() const noexcept { return has_value_; }
  std::int64_t age_ns(std::int64_t now_ns) const noexcept { return has_value_ ? now_ns - last_valid_ns_ : -1; }
  std::int64_t timeout_ns() const noexcept { return timeout_ns_; }
  // The newest accepted physical value of the signal at this index (DBC order).
  double value(int signal_index) const noexcept { return values_[static_cast<std::size_t>(signal_index)]; }

 private:
  const can_bus::MessageDef* message_ = nullptr;
  std::int64_t timeout_ns_ = 0;
  std::array<double, kMaxSignals> values_{};
  std::array<double, kMaxSignals> decoded_{};
  bool has_value_ = false;
  std::int64_t last_valid_ns_ = 0;
  double last_counter_ = -1.0;
};

}  // namespace hitch::hil::pxi
