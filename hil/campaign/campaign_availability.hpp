#pragma once
// The availability aggregates of a campaign (docs/hil-interface.md, "Availability"): per fault
// kind and over all runs, the runs that finished the path and the runs that stopped and why; and
// every run whose faults were all in the contract's ride-through column that did not finish
// (a defect), with the command that reproduces it.
#include <nlohmann/json.hpp>

#include <string>

namespace hitch::hil::campaign {

// records: campaign.json's `runs` (campaign_report.hpp's run_record: index, dir, seed, the
// drawn scenario as JSON and the summary, null when the run did not complete).
nlohmann::json availability_json(const nlohmann::json& records);
void availability_markdown(const nlohmann::json& availability, std::string& md);

}  // namespace hitch::hil::campaign
