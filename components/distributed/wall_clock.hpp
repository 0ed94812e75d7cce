#pragma once
// The monotonic clock as the solvers' timing clock and for the exchange's deadlines and polls.
#include <sys/prctl.h>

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

}  // namespace hitch::distributed
