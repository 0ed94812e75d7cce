#pragma once
// The CAN database (DBC) as hitch uses it: nodes, 11-bit messages, their signals with byte
// order, sign, scale, offset, range and unit, and two attributes per message
// (GenMsgCycleTime, HitchTimeoutMs). Built once at start-up by parse_dbc(); read-only after.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hitch::can_bus {

enum class ByteOrder : std::uint8_t { kIntel, kMotorola };  // DBC @1, @0

struct SignalDef {
  std::string name;
  std::uint16_t start_bit = 0;  // as written in the DBC: LSB (Intel) or MSB (Motorola)
  std::uint8_t length = 0;      // bits, 1..64
  ByteOrder byte_order = ByteOrder::kIntel;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  std::string comment;
  // Codec layout, computed by the parser: the raw value is (word >> shift) & mask, where word
  // is the 8 payload bytes read little-endian (Intel) or big-endian (Motorola).
  std::uint8_t shift = 0;
  std::uint64_t mask = 0;

  // A DBC range of [0|0] means "no range given" (the DBC editors' convention).
  bool has_range() const noexcept { return !(minimum == 0.0 && maximum == 0.0); }
};

struct MessageDef {
  std::uint32_t id = 0;  // 11-bit
  std::string name;
  std::uint8_t dlc = 0;
  std::string sender;
  std::vector<SignalDef> signals;
  int counter_index = -1;   // the signal named AliveCounter, if any
  int checksum_index = -1;  // the signal named Checksum, if any
  std::uint32_t cycle_time_ms = 0;  // GenMsgCycleTime; 0 if not given
  std::uint32_t timeout_ms = 0;     // HitchTimeoutMs; 0 if not given
  std::string comment;

  int signal_index(std::string_view signal_name) const noexcept;
};

inline constexpr std::string_view kCounterSignalName = "AliveCounter";
inline constexpr std::string_view kChecksumSignalName = "Checksum";

class CanDatabase {
 public:
  std::string version;
  std::vector<std::string> nodes;
  std::vector<MessageDef> messages;

  // O(1) lookup by 11-bit id; null for an id the database does not define.
  const MessageDef* find(std::uint32_t id) const noexcept;
  const MessageDef* find(std::string_view message_name) const noexcept;
  int message_index(std::uint32_t id) const noexcept {
    return id < index_by_id_.size() ? index_by_id_[id] : -1;
  }
  bool has_node(std::string_view node) const noexcept;

  // Rebuilds the id index after `messages` changed; the parser calls it.
  void rebuild_index() noexcept;

 private:
  std::array<std::int16_t, 2048> index_by_id_ = filled_index();
  static constexpr std::array<std::int16_t, 2048> filled_index() {
    std::array<std::int16_t, 2048> index{};
    index.fill(-1);
    return index;
  }
};

}  // namespace hitch::can_bus
