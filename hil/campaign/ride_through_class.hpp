#pragma once
// Which column of the availability contract (docs/hil-interface.md, "Availability") a drawn
// fault is in: one hitch must ride through (finish the path without an operator) or one after
// which it may stop. A run whose every fault is ride-through and that did not finish is a defect.
#include <nlohmann/json.hpp>

#include <string>

namespace hitch::hil::campaign {

// fault: one entry of a scenario's `faults` (as campaign.json's run.scenario.faults holds it).
// why: the contract's words for the column it is in.
bool is_ride_through(const nlohmann::json& fault, std::string* why = nullptr);

// Every fault of the scenario is ride-through (a scenario without faults is too).
bool all_ride_through(const nlohmann::json& scenario);

}  // namespace hitch::hil::campaign
