#include "framework/runtime/worker.hpp"

#include <chrono>

#include "framework/runtime/clock.hpp"

namespace hitch::rt {

Worker::Worker(Component& component, const MonotonicClock* wall_clock)
    : component_(component), wall_clock_(wall_clock), thread_([this] { loop(); }) {}

Worker::~Worker() {
  // A running job is waited for: the thread cannot be cancelled safely.
  for (;;) {
    std::uint32_t state = state_.load(std::memory_order_acquire);
    if (state == kRunning) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (state_.compare_exchange_weak(state, kStop, std::memory_order_acq_rel)) break;
  }
  state_.notify_all();
  thread_.join();
}

void Worker::release(const StepContext& context, std::int64_t extra_ns) noexcept {
  context_ = context;
  extra_ns_ = extra_ns;
  state_.store(kRunning, std::memory_order_release);
  state_.notify_one();
}

void Worker::acknowledge() noexcept {
  std::uint32_t expected = kDone;
  state_.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel);
}

bool Worker::wait_done(double wall_limit_s) const noexcept {
  // Wall time only bounds how long a lockstep run may hang on a stuck job; it never decides a
  // result of a job that finishes.
  // A signal left by a job that finished after an earlier wait gave up is taken and the state
  // checked again.
  const auto limit = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(wall_limit_s));
  while (!done()) {
    if (!done_signal_.try_acquire_until(limit)) return done();
  }
  return true;
}

void Worker::loop() noexcept {
  for (;;) {
    std::uint32_t state = state_.load(std::memory_order_acquire);
    while (state != kRunning) {
      if (state == kStop) return;
      state_.wait(state, std::memory_order_acquire);
      state = state_.load(std::memory_order_acquire);
    }
    const std::int64_t start_ns = wall_clock_ != nullptr ? wall_clock_->now_ns() : 0;
    result_ = component_.run_step(context_);
    if (wall_clock_ != nullptr && extra_ns_ > 0) wall_clock_->sleep_until(wall_clock_->now_ns() + extra_ns_);
    exec_ns_ = wall_clock_ != nullptr ? wall_clock_->now_ns() - start_ns : 0;
    state_.store(kDone, std::memory_order_release);
    state_.notify_all();
    if (wall_clock_ == nullptr) done_signal_.release();
  }
}

}  // namespace hitch::rt
