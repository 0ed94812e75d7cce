#pragma once
// Replays a record log into one component: each recorded step's latched inputs are injected,
// the step is run with the recorded tick and time, and every output it writes is compared
// byte for byte with the recorded one. Steps whose result the runtime discarded (overrun,
// timed out, error) are run, so the component's state follows the original, but not compared.
// An event subscriber gets the runtime events recorded for each of its steps. A step whose
// deadline lies past the record's last tick and whose outputs the record lacks is run but not
// compared: the record ended before the runtime published or discarded it.
#include <cstdint>
#include <string>

#include "framework/runtime/component.hpp"
#include "framework/runtime/record_log.hpp"

namespace hitch::rt {

struct ReplayResult {
  std::uint64_t steps = 0;
  std::uint64_t compared_outputs = 0;
  std::uint64_t mismatches = 0;
  std::uint64_t unresolved_steps = 0;  // released before the record ended, resolved after it
  std::string first_mismatch;  // "tick 1203 (step 12): filter.out differs from the record"
  std::uint64_t first_mismatch_tick = 0;
  std::string error;           // the log does not fit the component
  bool identical() const { return error.empty() && mismatches == 0 && steps > 0; }
};

// component: a fresh instance, configured and activated as in the recorded run (same
// parameters and seed); its ports must match the log's port table for `name`.
ReplayResult replay_component(const RecordedLog& log, const std::string& name, Component& component);

}  // namespace hitch::rt
