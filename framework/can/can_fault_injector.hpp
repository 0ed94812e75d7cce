#pragma once
// Faults for the HIL's buses: drop, delay and corrupt frames, deterministically from a seed.
// A rule matches one id or every id; the first matching rule decides a frame's fate. Corruption
// flips one payload bit, which the E2E checksum of every hitch message must catch (a CRC
// detects every single-bit error). Bus-off is a bus operation, not a per-frame rule: see the
// buses' inject_bus_off().
#include <linux/can.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace hitch::can {

inline constexpr std::uint32_t kEveryId = 0xFFFFFFFFu;

struct CanFaultRule {
  std::uint32_t id = kEveryId;  // 11-bit id, or kEveryId
  double drop_probability = 0.0;
  double corrupt_probability = 0.0;
  double delay_probability = 0.0;
  std::int64_t delay_ns = 0;    // how late a delayed frame arrives
};

struct CanFaultDecision {
  bool drop = false;
  bool corrupted = false;
  std::int64_t delay_ns = 0;
};

struct CanFaultCounts {
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;
};

class CanFaultInjector {
 public:
  static constexpr std::size_t kMaxRules = 16;

  explicit CanFaultInjector(std::uint64_t seed) noexcept : state_(seed) {}

  // False when the table is full or the rule is invalid (probability outside [0, 1],
  // negative delay).
  bool add_rule(const CanFaultRule& rule) noexcept;
  void clear_rules() noexcept { rule_count_ = 0; }

  // Decides the fate of one frame on its way to the bus; may flip a bit of `frame`.
  CanFaultDecision apply(can_frame& frame) noexcept;

  const CanFaultCounts& counts() const noexcept { return counts_; }

 private:
  double next_unit() noexcept;          // uniform in [0, 1)
  std::uint64_t next_u64() noexcept;    // splitmix64: same sequence on every platform

  std::uint64_t state_;
  std::array<CanFaultRule, kMaxRules> rules_{};
  std::size_t rule_count_ = 0;
  CanFaultCounts counts_{};
};

}  // namespace hitch::can
