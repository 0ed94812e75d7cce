#pragma once
// The monotonic clock as the solvers' timing clock and for the exchange's deadlines and polls.
#include <pthread.h>
#include <sys/prctl.h>

#include <cstring>
#include <string>

#include "components/ocp/solve_status.hpp"
#include "framework/runtime/clock.hpp"

namespace hitch::distributed {

class WallClock final : public ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override { return clock_.now_ns(); }
  void sleep_until(std::int64_t deadline_ns) const noexcept { clock_.sleep_until(deadline_ns); }

 private:
  rt::MonotonicClock clock_;
};

// The calling thread's timer slack to 1 us (the default 50 us would add to every short poll of
// the exchange). Best effort: a refusal only coarsens the polls.
inline void use_fine_timer_slack() noexcept { prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL); }

// The calling thread under SCHED_FIFO at `priority` (1..99). Empty, or why the system refused
// (no CAP_SYS_NICE, rtprio limit): the thread then keeps its normal priority.
inline std::string use_fifo_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  return rc == 0 ? std::string() : "SCHED_FIFO " + std::to_string(priority) + " refused (" + std::strerror(rc) + ")";
}

}  // namespace hitch::distributed
