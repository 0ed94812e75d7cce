#pragma once
// Receivers in the style of panda's safety layer: every frame of every message is checked for
// DLC, checksum, alive counter and range, and the message for its age; each failure is a
// counted fault with a reason, and the latest valid value is kept with its time. Time is an
// argument (the caller's clock), never read here. No allocation after configure().
#include <linux/can.h>

#include <cstdint>
#include <span>
#include <vector>

#include "contracts/dbc/can_database.hpp"

namespace hitch::can_bus {

enum class ChecksumVerdict : std::uint8_t { kOk, kMismatch, kNotChecked };
// kFirst: no reference counter yet (first frame, or first after a timeout): accepted.
// kSkip: frames were lost; the frame itself is valid and accepted, the skip is counted.
// kRepeat: the sender repeated a frame (frozen or replayed): rejected.
enum class CounterVerdict : std::uint8_t { kOk, kFirst, kRepeat, kSkip, kNotChecked };
enum class FrameFault : std::uint8_t {
  kNone,
  kUnknownId,     // not in the database
  kNotStandard,   // extended, remote or error frame: hitch's messages are 11-bit data frames
  kBadDlc,        // length differs from the DBC's
  kBadChecksum,
  kCounterRepeat,
  kOutOfRange,    // a physical value outside the DBC [min|max]
};

const char* to_string(ChecksumVerdict verdict) noexcept;
const char* to_string(CounterVerdict verdict) noexcept;
const char* to_string(FrameFault fault) noexcept;

struct FrameCheck {
  FrameFault fault = FrameFault::kNone;  // kNone: the frame's values were accepted
  ChecksumVerdict checksum = ChecksumVerdict::kNotChecked;
  CounterVerdict counter = CounterVerdict::kNotChecked;
  int out_of_range_signal = -1;  // signal index, for kOutOfRange
  bool accepted() const noexcept { return fault == FrameFault::kNone; }
};

struct MessageFaultCounts {
  std::uint64_t accepted = 0;
  std::uint64_t bad_dlc = 0;
  std::uint64_t bad_checksum = 0;
  std::uint64_t counter_repeat = 0;
  std::uint64_t counter_skip = 0;  // accepted frames that followed lost ones
  std::uint64_t frames_lost = 0;   // sum of the skips' gaps
  std::uint64_t out_of_range = 0;
  std::uint64_t timeouts = 0;      // each transition from fresh to stale
  std::uint64_t faults() const noexcept { return bad_dlc + bad_checksum + counter_repeat + counter_skip + out_of_range + timeouts; }
};

class MessageReceiver {
 public:
  // timeout_ns 0: the message is never stale (no timeout configured).
  void configure(const MessageDef& message, std::int64_t timeout_ns);

  // Checks one frame whose id is this message's; never allocates.
  FrameCheck on_frame(const can_frame& frame, std::int64_t now_ns) noexcept;
  // Marks the message stale once its age passes the timeout (counted once per transition).
  void check_timeout(std::int64_t now_ns) noexcept;

  const MessageDef& message() const noexcept { return *message_; }
  bool has_value() const noexcept { return has_value_; }
  bool is_stale(std::int64_t now_ns) const noexcept;
  // Time since the last valid frame; negative if there has never been one.
  std::int64_t age_ns(std::int64_t now_ns) const noexcept { return has_value_ ? now_ns - last_valid_ns_ : -1; }
  // The latest valid physical values, one per signal in DBC order.
  std::span<const double> values() const noexcept { return values_; }
  // Values of the last frame checked, valid or not (for diagnostics and `hitch can decode`).
  std::span<const double> last_decoded() const noexcept { return scratch_; }
  const MessageFaultCounts& faults() const noexcept { return counts_; }
  std::int64_t timeout_ns() const noexcept { return timeout_ns_; }

 private:
  const MessageDef* message_ = nullptr;
  std::int64_t timeout_ns_ = 0;
  std::vector<double> values_;
  std::vector<double> scratch_;
  bool has_value_ = false;
  bool stale_ = true;
  bool has_counter_reference_ = false;
  std::uint8_t last_counter_ = 0;
  std::int64_t last_valid_ns_ = 0;
  MessageFaultCounts counts_{};
};

struct ReceiverSetCounts {
  std::uint64_t unknown_id = 0;
  std::uint64_t not_standard = 0;
};

// One receiver per message of a database, dispatched by id in O(1).
class CanReceiverSet {
 public:
  // Timeouts: the DBC's HitchTimeoutMs, else 3 x GenMsgCycleTime, else default_timeout_ns.
  void configure(const CanDatabase& database, std::int64_t default_timeout_ns);

  FrameCheck on_frame(const can_frame& frame, std::int64_t now_ns) noexcept;
  void check_timeouts(std::int64_t now_ns) noexcept;

  const MessageReceiver* find(std::uint32_t id) const noexcept;
  std::span<const MessageReceiver> receivers() const noexcept { return receivers_; }
  const ReceiverSetCounts& counts() const noexcept { return counts_; }
  // The receiver a frame went to (null for an unknown id or a non-standard frame).
  const MessageReceiver* receiver_for(const can_frame& frame) const noexcept;

 private:
  const CanDatabase* database_ = nullptr;
  std::vector<MessageReceiver> receivers_;
  ReceiverSetCounts counts_{};
};

}  // namespace hitch::can_bus
