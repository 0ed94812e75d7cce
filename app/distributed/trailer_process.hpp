#pragma once
// `hitch distributed trailer`: the trailer process. Opens its side of the link, waits for the
// tractor process, then answers each request with the iDiNMPC's plan (trailer_side.hpp) until
// `stop` is set or run_s elapses. When several requests are queued only the newest is answered:
// the tractor has given up on the older ones.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "app/distributed/dds_link.hpp"
#include "components/nmpc/nmpc_config.hpp"

namespace hitch::distributed {

struct TrailerProcessOptions {
  LinkSettings link;
  nmpc::NmpcConfig nmpc{};
  double run_s = 0.0;             // 0: until stop
  std::int64_t poll_ns = 20'000;  // how often the loop looks at the bridge's queue
  int fifo_priority = 0;          // > 0: this thread under SCHED_FIFO, the bridge's 10 below
};

struct TrailerProcessResult {
  std::string error;              // set-up failure; empty otherwise
  std::uint64_t answered = 0;
  std::uint64_t refused = 0;      // requests the TrailerSide refused (answered with a status)
  std::uint64_t skipped = 0;      // older queued requests superseded by a newer one
  std::uint64_t queue_full = 0;   // answers the bridge's queue refused
  std::vector<std::string> warnings;  // real-time priorities the system refused
};

TrailerProcessResult run_trailer_process(const TrailerProcessOptions& options, const std::atomic<bool>& stop);

}  // namespace hitch::distributed
