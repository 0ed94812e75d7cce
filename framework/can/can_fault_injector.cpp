#include "framework/can/can_fault_injector.hpp"

#include "framework/can/can_frame_compat.hpp"

namespace hitch::can {

bool CanFaultInjector::add_rule(const CanFaultRule& rule) noexcept {
  const auto is_probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (rule_count_ == kMaxRules) return false;
  if (!is_probability(rule.drop_probability) || !is_probability(rule.corrupt_probability) ||
      !is_probability(rule.delay_probability) || rule.delay_ns < 0) {
    return false;
  }
  rules_[rule_count_++] = rule;
  return true;
}

std::uint64_t CanFaultInjector::next_u64() noexcept {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double CanFaultInjector::next_unit() noexcept {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

CanFaultDecision CanFaultInjector::apply(can_frame& frame) noexcept {
  CanFaultDecision decision;
  const std::uint32_t id = frame.can_id & CAN_SFF_MASK;
  for (std::size_t i = 0; i < rule_count_; ++i) {
    const CanFaultRule& rule = rules_[i];
    if (rule.id != kEveryId && (rule.id != id || (frame.can_id & CAN_EFF_FLAG) != 0)) continue;
    // Every probability draws one number, always in the same order, so a run's fault
    // pattern depends only on the seed and the frame sequence.
    const double drop_draw = next_unit();
    const double corrupt_draw = next_unit();
    const double delay_draw = next_unit();
    const std::uint64_t bit_draw = next_u64();
    if (drop_draw < rule.drop_probability) {
      decision.drop = true;
      ++counts_.dropped;
      return decision;
    }
    if (corrupt_draw < rule.corrupt_probability && frame_length(frame) > 0) {
      const unsigned bit = static_cast<unsigned>(bit_draw % (8u * frame_length(frame)));
      frame.data[bit / 8] = static_cast<std::uint8_t>(frame.data[bit / 8] ^ (1u << (bit % 8)));
      decision.corrupted = true;
      ++counts_.corrupted;
    }
    if (delay_draw < rule.delay_probability && rule.delay_ns > 0) {
      decision.delay_ns = rule.delay_ns;
      ++counts_.delayed;
    }
    return decision;
  }
  return decision;
}

}  // namespace hitch::can
