#pragma once
// The thread a long-running component's step runs on. The cyclic thread releases a job and
// never waits for it in real time; at the deadline it asks whether the job is done. A job that
// never finishes (a solver stuck in a loop) keeps only this thread busy.
#include <atomic>
#include <cstdint>
#include <semaphore>
#include <thread>

#include "framework/runtime/component.hpp"

namespace hitch::rt {

class MonotonicClock;

class Worker {
 public:
  Worker(Component& component, const MonotonicClock* wall_clock);  // wall_clock: nullptr in lockstep
  ~Worker();  // joins; waits for a running job to return
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  bool busy() const noexcept { return state_.load(std::memory_order_acquire) == kRunning; }
  bool done() const noexcept { return state_.load(std::memory_order_acquire) == kDone; }
  // Only when !busy(). extra_ns: injected extra execution time, slept after the step (real time).
  void release(const StepContext& context, std::int64_t extra_ns) noexcept;
  // Valid when done(); acknowledge() makes the worker idle again.
  ReturnCode result() const noexcept { return result_; }
  std::int64_t exec_ns() const noexcept { return exec_ns_; }
  void acknowledge() noexcept;
  // Lockstep: waits up to wall_limit_s for the job; false if it did not finish in time.
  bool wait_done(double wall_limit_s) const noexcept;

 private:
  static constexpr std::uint32_t kIdle = 0, kRunning = 1, kDone = 2, kStop = 3;
  void loop() noexcept;

  Component& component_;
  const MonotonicClock* wall_clock_;
  StepContext context_{};
  std::int64_t extra_ns_ = 0;
  ReturnCode result_ = ReturnCode::ok;
  std::int64_t exec_ns_ = 0;
  std::atomic<std::uint32_t> state_{kIdle};
  // Lockstep only: signalled when a job is done, so wait_done() sleeps in the kernel until then
  // instead of polling (a poll's sleep costs the run its timer slack on every job).
  mutable std::counting_semaphore<> done_signal_{0};
  std::thread thread_;
};

}  // namespace hitch::rt
