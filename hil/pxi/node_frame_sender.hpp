#pragma once
// How an emulated ECU sends one periodic DBC message: on the grid of the DBC's
// GenMsgCycleTime, with its alive counter (+1 mod 16 per frame sent) and the codec's CRC,
// values clamped into the DBC range (and counted), a non-finite value withheld (and counted).
// The HIL's own sender, written apart from the vehicle's (components/vehicle_io), so that a
// scheduling or counter bug on the vehicle side shows up against the emulated nodes instead of
// being shared by both. The DBC (schemas/hitch.dbc) and its codec are the shared contract.
// The grid starts at the first tick unless configure() names the first cycle's time (an ECU
// starts its cycle when it powers up, and on CLOCK_MONOTONIC 0 would be the boot). No
// allocation after configure().
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "contracts/dbc/can_database.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::hil::pxi {

struct NodeSendCounts {
  std::uint64_t sent = 0;
  std::uint64_t clamped = 0;
  std::uint64_t not_finite = 0;
  std::uint64_t encode_errors = 0;
  std::uint64_t send_refused = 0;
};

class NodeFrameSender {
 public:
  static constexpr std::size_t kMaxSignals = 8;

  // Empty on success, else why (unknown message, no cycle time, too many signals). Without
  // first_due_ns the first cycle is due at the first tick.
  std::string configure(const can_bus::CanDatabase& database, std::string_view message_name);
  std::string configure(const can_bus::CanDatabase& database, std::string_view message_name,
                        std::int64_t first_due_ns);

  int signal(std::string_view name) const noexcept;  // -1 if the message has none of that name
  void set(int signal_index, double physical) noexcept;

  // Whether a cycle is due at now_ns (always at the first tick of an unanchored grid).
  bool due(std::int64_t now_ns) const noexcept;
  // Sends if a cycle is due at now_ns (the next one then falls on the grid after now_ns).
  bool send_if_due(can::CanTransport& transport, std::int64_t now_ns) noexcept;
  // A silent cycle: as send_if_due, without sending.
  bool skip_if_due(std::int64_t now_ns) noexcept;
  bool send(can::CanTransport& transport) noexcept;  // now, whatever the schedule

  std::int64_t period_ns() const noexcept { return period_ns_; }
  const NodeSendCounts& counts() const noexcept { return counts_; }

 private:
  bool take_due_cycle(std::int64_t now_ns) noexcept;

  const can_bus::MessageDef* message_ = nullptr;
  std::array<double, kMaxSignals> values_{};
  std::int64_t period_ns_ = 0;
  std::int64_t first_due_ns_ = 0;
  bool grid_anchored_ = false;  // false until the first tick when configure() named no time
  std::int64_t cycles_taken_ = 0;  // the grid's cycles sent or skipped, from first_due_ns_
  std::uint8_t alive_counter_ = 0;
  NodeSendCounts counts_{};
};

}  // namespace hitch::hil::pxi
