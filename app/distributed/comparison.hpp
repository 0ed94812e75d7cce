#pragma once
// `hitch distributed tractor`: the paper path driven by the single-process cooperative set and
// then by the two-process one (this process the tractor, the trailer process over `link`), the
// same number of samples at the same pace, and what distribution adds to the latency:
//   exchange   request ready -> the trailer's plan of that sample taken here
//   added      exchange minus the trailer's own solve (measured in its process, sent in the plan)
//   sample     inputs ready -> both steering angles known (paper_loop.hpp), each variant
// Median and p99 are nearest-rank over the samples (misses excluded from exchange and added).
#include <atomic>
#include <cstdint>
#include <string>

#include "app/demo/run_statistics.hpp"
#include "app/distributed/distributed_tractor.hpp"
#include "app/distributed/paper_loop.hpp"

namespace hitch::distributed {

struct ComparisonOptions {
  LoopOptions loop{};
  std::uint32_t samples = 900;
  std::int64_t period_ns = 200'000'000;  // one sample per period; 0: back to back
  ExchangeOptions exchange{};
  std::int64_t match_timeout_ns = 20'000'000'000;
  // Looked at before each sample and while waiting for the trailer process: when it turns true
  // (SIGINT/SIGTERM) the comparison ends with the samples taken so far.
  const std::atomic<bool>* stop = nullptr;
};

struct ComparisonReport {
  std::string error;
  bool interrupted = false;  // stopped by ComparisonOptions::stop: the figures are of the samples so far
  std::uint32_t single_samples = 0;
  std::uint32_t distributed_samples = 0;
  std::uint32_t identical_samples = 0;  // both angles bit-identical, counted up to the first difference
  std::int64_t first_difference = -1;   // sample index, -1 when none
  ExchangeCounts counts{};
  demo::TimingSummary single_sample;
  demo::TimingSummary single_trailer_solve;
  demo::TimingSummary distributed_sample;
  demo::TimingSummary exchange;
  demo::TimingSummary trailer_solve;
  demo::TimingSummary added;
};

ComparisonReport run_comparison(const reference::Path& path, const ComparisonOptions& options, TractorLink& link);

}  // namespace hitch::distributed
