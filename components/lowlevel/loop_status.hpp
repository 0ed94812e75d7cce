#pragma once
// What one step of a low-level loop did; ros2_control style, the caller looks at it.
#include <cstdint>

namespace hitch::lowlevel {

enum class LoopStatus : std::uint8_t {
  kOk = 0,
  kSaturated,        // the output was clamped to its limits
  kRateLimited,      // the output change was clamped to the rate limit
  kNonFiniteInput,   // a setpoint or measurement was NaN/Inf: output held, state unchanged
};

constexpr const char* to_string(LoopStatus status) noexcept {
  switch (status) {
    case LoopStatus::kOk: return "ok";
    case LoopStatus::kSaturated: return "saturated";
    case LoopStatus::kRateLimited: return "rate_limited";
    case LoopStatus::kNonFiniteInput: return "non_finite_input";
  }
  return "unknown";
}

}  // namespace hitch::lowlevel
