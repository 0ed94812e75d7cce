#pragma once
// One periodic DBC message as a sender keeps it: the physical values to send, the alive
// counter (+1 mod 16 per frame sent), the cycle time from the DBC's GenMsgCycleTime, and the
// CRC the codec computes. Values outside the DBC range are clamped (and counted), as a sensor
// or a command saturates; a non-finite value is not sent at all (and counted). The vehicle's
// actuator link sends with it; the HIL's emulated nodes have their own
// (hil/pxi/node_frame_sender.hpp), so that the two are tested against each other. The first
// frame is due at the first tick unless configure() names a time: on CLOCK_MONOTONIC "0" is
// the boot, and a late tick skips the missed cycles in one step rather than one per period.
// No allocation after configure().
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "contracts/dbc/can_database.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::vehicle_io {

struct CyclicSendCounts {
  std::uint64_t sent = 0;
  std::uint64_t clamped = 0;      // values clamped into the DBC range
  std::uint64_t not_finite = 0;   // frames withheld because a value was NaN or infinite
  std::uint64_t encode_errors = 0;
  std::uint64_t send_refused = 0;  // the transport said would-block, bus-off, closed or error
  can::CanIoStatus last_status = can::CanIoStatus::kOk;
};

class CyclicFrameSender {
 public:
  static constexpr std::size_t kMaxSignals = 8;

  static constexpr std::int64_t kAtFirstTick = INT64_MIN;

  // Empty on success, else why (unknown message, no cycle time, too many signals).
  std::string configure(const can_bus::CanDatabase& database, std::string_view message_name,
                        std::int64_t first_due_ns = kAtFirstTick);

  // Index of a signal of this message (for set()); -1 if it has none of that name.
  int signal(std::string_view name) const noexcept;
  void set(int signal_index, double physical) noexcept;

  bool due(std::int64_t now_ns) const noexcept { return next_due_ns_ == kAtFirstTick || now_ns >= next_due_ns_; }
  // Sends if due (and schedules the next on the cycle grid); true if a frame went out.
  bool send_if_due(can::CanTransport& transport, std::int64_t now_ns) noexcept;
  // A silent cycle: advances the schedule as if sent, sends nothing; true if one was due.
  bool skip_if_due(std::int64_t now_ns) noexcept;
  // Sends now, whatever the schedule.
  bool send(can::CanTransport& transport) noexcept;

  const can_bus::MessageDef& message() const noexcept { return *message_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }
  const CyclicSendCounts& counts() const noexcept { return counts_; }
  std::uint8_t next_counter() const noexcept { return counter_; }
  // kAtFirstTick until the first tick.
  std::int64_t next_due_ns() const noexcept { return next_due_ns_; }

 private:
  void advance_schedule(std::int64_t now_ns) noexcept;

  const can_bus::MessageDef* message_ = nullptr;
  std::array<double, kMaxSignals> values_{};
  std::int64_t period_ns_ = 0;
  std::int64_t next_due_ns_ = 0;
  std::uint8_t counter_ = 0;
  CyclicSendCounts counts_{};
};

}  // namespace hitch::vehicle_io
