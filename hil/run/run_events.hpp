#pragma once
// events.jsonl of a HIL run: one JSON object per line, in time order (stable for equal times):
// every supervisor event (mode transitions, faults raised, cleared, released), every injected
// fault's start and end ("source": "hil"), and each fault's detection as the run judged it.
#include <string>
#include <vector>

#include "hil/run/fault_injector.hpp"
#include "hil/run/fault_judge.hpp"
#include "supervisor/supervisor_event.hpp"

namespace hitch::hil {

bool write_events_jsonl(const std::string& path, const std::vector<supervisor::SupervisorEvent>& events,
                        const FaultInjector& injector, const std::vector<FaultOutcome>& outcomes);

}  // namespace hitch::hil
