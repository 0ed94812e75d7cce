#pragma once
// Faults and events the runtime raises. They reach event-subscribing components (the
// supervisor) within the tick they are raised, and the event log off the real-time path.
#include <cstdint>
#include <string_view>

namespace hitch::rt {

enum class EventKind : std::uint8_t {
  deadline_overrun,    // a step ran past its budget; measured_ns is how long it ran (so far)
  persistent_overrun,  // the leaky overrun counter crossed its limit
  cycle_slip,          // a release was skipped because the previous step was still running
  watchdog_expired,    // no heartbeat within one period of the component's rate group
  watchdog_recovered,  // heartbeats are back
  component_error,     // a lifecycle function or step returned an error
  stale_input,         // an input's sample is older than its connection's max_age
  input_fresh,         // that input is fresh again
  component_recovered, // recover() brought the component back to inactive
  events_lost,         // a subscriber's cursor fell behind the event ring (count in measured_ns)
};

std::string_view to_string(EventKind kind) noexcept;

inline constexpr std::uint16_t kNoPort = 0xFFFF;

struct Event {
  EventKind kind = EventKind::deadline_overrun;
  bool cooperative = false;        // overrun reported by the component itself (timed_out)
  std::uint16_t component = 0;     // index in Runtime::component_names()
  std::uint16_t input = kNoPort;   // input index within the component, for stale_input
  std::uint64_t tick = 0;
  std::int64_t time_ns = 0;        // clock time of the tick that raised it
  std::int64_t measured_ns = 0;    // execution time for overruns, age for stale inputs
};

}  // namespace hitch::rt
