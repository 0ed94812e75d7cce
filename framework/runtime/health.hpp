#pragma once
// Health telemetry that every component publishes on its built-in "health" output port.
#include <cstdint>

namespace hitch::rt {

enum class LifecycleState : std::uint8_t { unconfigured, inactive, active, error };

struct ComponentHealth {
  LifecycleState state = LifecycleState::unconfigured;
  bool watchdog_expired = false;
  bool persistent_overrun = false;
  std::uint32_t overruns = 0;           // total deadline overruns
  std::uint32_t overrun_level = 0;      // leaky counter: +up per overrun, -1 per on-time step
  std::uint32_t cycle_slips = 0;        // releases skipped because the previous step still ran
  std::uint32_t watchdog_expiries = 0;
  std::uint32_t errors = 0;
  std::uint64_t steps = 0;              // completed steps (the heartbeat)
  std::int64_t last_exec_ns = 0;
  std::int64_t max_exec_ns = 0;
};

// F Prime style: an overrun adds `up`, an on-time step takes one away; crossing `limit` is a
// persistent overrun, which clears only when the level has drained back to zero.
class LeakyCounter {
 public:
  LeakyCounter(std::uint32_t up, std::uint32_t limit) noexcept : up_(up), limit_(limit) {}
  // Returns true when this call made the counter cross its limit.
  bool overrun() noexcept {
    const bool was = tripped_;
    level_ += up_;
    tripped_ = tripped_ || level_ >= limit_;
    return tripped_ && !was;
  }
  void on_time() noexcept {
    if (level_ > 0) --level_;
    if (level_ == 0) tripped_ = false;
  }
  std::uint32_t level() const noexcept { return level_; }
  bool tripped() const noexcept { return tripped_; }

 private:
  std::uint32_t up_;
  std::uint32_t limit_;
  std::uint32_t level_ = 0;
  bool tripped_ = false;
};

}  // namespace hitch::rt
