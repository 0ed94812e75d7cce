#pragma once
// events.jsonl of a HIL run: one JSON object per line, in time order (stable for equal times):
// every supervisor event (mode transitions, faults raised, cleared, released), every injected
// fault's start and end ("source": "hil"), each fault's detection as the run judged it, and
// each reset of the estimator's arrival cost ("source": "estimator", "event": "prior_reset").
#include <string>
#include <vector>

#include "hil/run/fault_injector.hpp"
#include "hil/run/fault_judge.hpp"
#include "hil/run/run_summary.hpp"
#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::hil {

bool write_events_jsonl(const std::string& path, const std::vector<supervisor::SupervisorEvent>& events,
                        const FaultInjector& injector, const std::vector<FaultOutcome>& outcomes,
                        const std::vector<EstimatorEvent>& estimator_events = {});

}  // namespace hitch::hil
