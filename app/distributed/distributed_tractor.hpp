#pragma once
// The tractor process's per-sample exchange (paper section 3, the distributed architecture on
// two processes): at sample k it publishes the trailer's request as soon as the state is ready,
// runs its own RTI while the trailer process runs its own, then waits for the trailer's plan of
// sample k up to the deadline. A plan of k that comes later is still taken at the next sample
// (it is then exactly the plan the single-process set would hold); on a miss the trailer's
// steering for k is its newest plan shifted to k, or its measured steering before any plan.
// step() never allocates, locks or throws: the DDS calls happen on the bridge's threads.
#include <cstdint>

#include "app/distributed/dds_link.hpp"
#include "app/distributed/sample_controller.hpp"
#include "app/distributed/tractor_side.hpp"
#include "app/distributed/wall_clock.hpp"

namespace hitch::distributed {

struct ExchangeOptions {
  std::int64_t deadline_ns = 200'000'000;  // from the state being ready: the 5 Hz period
  std::int64_t poll_ns = 20'000;           // how often the wait looks at the bridge's queue
};

struct ExchangeCounts {
  std::uint64_t samples = 0;
  std::uint64_t on_time = 0;        // the trailer's plan of the sample came before the deadline
  std::uint64_t missed = 0;         // it did not: the shifted older plan (or measured steering) was used
  std::uint64_t late_taken = 0;     // a missed sample's plan taken at a later sample
  std::uint64_t rejected = 0;       // answers refused by TractorSide::accept (stale, refused, malformed)
  std::uint64_t queue_full = 0;     // requests the bridge's queue refused
};

class DistributedTractor final : public SampleController {
 public:
  DistributedTractor(TractorSide& side, TractorLink& link, const ExchangeOptions& options) noexcept
      : side_(side), link_(link), options_(options) {}

  int horizon() const noexcept override { return side_.horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override { side_.set_node(k, r, s); }
  void set_measured_steering(const nmpc::MeasuredSteering& m) noexcept override { side_.set_measured_steering(m); }
  void reset(const State& x0) noexcept override { side_.reset(x0); }
  SampleOutput step(std::uint32_t sample, const State& x0) noexcept override;

  const ExchangeCounts& counts() const noexcept { return counts_; }

 private:
  // Takes every queued answer; true when the plan of `sample` was among them.
  bool drain(std::uint32_t sample, std::int64_t& solve_ns) noexcept;

  TractorSide& side_;
  TractorLink& link_;
  ExchangeOptions options_;
  WallClock clock_;
  ExchangeCounts counts_;
  hitch_msg_TrailerPlan scratch_{};
};

}  // namespace hitch::distributed
