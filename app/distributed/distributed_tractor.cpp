#include "app/distributed/distributed_tractor.hpp"

namespace hitch::distributed {

bool DistributedTractor::drain(std::uint32_t sample, std::int64_t& solve_ns) noexcept {
  bool got = false;
  while (link_.try_take(scratch_)) {
    const bool late = scratch_.sample < sample;
    if (!side_.accept(scratch_)) {
      ++counts_.rejected;
      continue;
    }
    if (late) ++counts_.late_taken;
    if (scratch_.sample == sample) {
      got = true;
      solve_ns = scratch_.solve_ns;
    }
  }
  return got;
}

SampleOutput DistributedTractor::step(std::uint32_t sample, const State& x0) noexcept {
  SampleOutput out;
  ++counts_.samples;
  const std::int64_t ready_ns = clock_.now_ns();
  std::int64_t trailer_solve_ns = 0;
  drain(sample, trailer_solve_ns);  // a plan of an earlier sample that came after its deadline
  if (!link_.publish(side_.request(sample, x0, ready_ns))) ++counts_.queue_full;
  const TractorSolve own = side_.solve(sample, x0, nullptr);
  const std::int64_t deadline_ns = ready_ns + options_.deadline_ns;
  bool got = drain(sample, trailer_solve_ns);
  std::int64_t now_ns = clock_.now_ns();
  while (!got && now_ns < deadline_ns) {
    clock_.sleep_until(std::min(now_ns + options_.poll_ns, deadline_ns));
    got = drain(sample, trailer_solve_ns);
    now_ns = clock_.now_ns();
  }
  out.tractor_rad = own.tractor_rad;
  out.trailer_rad = side_.trailer_steering(sample);
  out.status = own.status;
  out.partner_on_time = got;
  if (got) {
    ++counts_.on_time;
    out.exchange_ns = now_ns - ready_ns;
    out.trailer_solve_ns = trailer_solve_ns;
    if (out.status == ocp::SolveStatus::kSuccess) out.status = side_.trailer_status();
  } else {
    ++counts_.missed;
  }
  return out;
}

}  // namespace hitch::distributed
