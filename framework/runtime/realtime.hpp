#pragma once
// Real-time settings for the calling thread: SCHED_FIFO priority, CPU affinity, mlockall.
// Each is applied where the system permits and otherwise reported as a warning: the runtime
// still runs, with worse jitter, and the report says why.
#include <string>
#include <vector>

namespace hitch::rt {

struct RealtimeSettings {
  int fifo_priority = 0;  // 1..99 for SCHED_FIFO; 0 leaves the scheduling policy alone
  int cpu = -1;           // pin to this CPU; -1 leaves the affinity alone
  bool lock_memory = false;
};

// Returns the warnings (empty when everything asked for was applied).
std::vector<std::string> apply_realtime_settings(const RealtimeSettings& settings);

}  // namespace hitch::rt
