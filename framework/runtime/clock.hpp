#pragma once
// Time is an input. The runtime and components ask a Clock; in lockstep the HIL advances a
// SimulatedClock and nothing on the path reads wall time, so runs replay bit for bit.
#include <atomic>
#include <cstdint>

namespace hitch::rt {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const noexcept = 0;
  virtual bool simulated() const noexcept = 0;
};

class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::int64_t start_ns = 0) noexcept : now_ns_(start_ns) {}
  std::int64_t now_ns() const noexcept override { return now_ns_.load(std::memory_order_acquire); }
  bool simulated() const noexcept override { return true; }
  void advance(std::int64_t delta_ns) noexcept { now_ns_.fetch_add(delta_ns, std::memory_order_acq_rel); }
  void set(std::int64_t now_ns) noexcept { now_ns_.store(now_ns, std::memory_order_release); }

 private:
  std::atomic<std::int64_t> now_ns_;
};

// CLOCK_MONOTONIC, and absolute-deadline sleeps on it (no drift from relative sleeps).
class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override;
  bool simulated() const noexcept override { return false; }
  void sleep_until(std::int64_t deadline_ns) const noexcept;
};

}  // namespace hitch::rt
