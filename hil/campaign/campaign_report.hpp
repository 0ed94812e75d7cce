#pragma once
// campaign.json and campaign.md of a campaign (specs/hil-interface.md, Campaigns): every run's
// seed, drawn scenario, exit and summary, and the aggregates: runs, completed, unsafe (a run
// that did not complete is unsafe, rule 5 of the spec), unsafe reasons, detection latency per
// fault kind (detected_at_s - at_s over the completed runs; p50 and p99 nearest-rank, max) and
// the modes each fault kind led to (its `response`); for a grid, per combination of the axes:
// unsafe runs, mean and max tracking error, the most severe mode reached, detection latency.
// campaign.md is written from campaign.json, so the two never disagree.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "hil/campaign/campaign_spec.hpp"
#include "hil/campaign/process_pool.hpp"
#include "hil/campaign/scenario_draw.hpp"

namespace hitch::hil::campaign {

struct RunResult {
  const DrawnRun* run = nullptr;
  std::string dir;                      // relative to the campaign's folder: runs/NNNN
  ChildResult child;
  std::optional<nlohmann::json> summary;  // summary.json, when the run completed
  std::string incomplete_reason;          // empty when completed
};

// Mode severity as the supervisor orders its modes. The modes from the first change with reason
// path_complete on (the brake at the path's end and the standstill after it) are the normal end
// of a run and do not count as reached.
int mode_severity(const std::string& mode) noexcept;
std::string most_severe_mode(const nlohmann::json& summary);

nlohmann::json campaign_json(const CampaignSpec& spec, const std::vector<RunResult>& results, int jobs,
                             double wall_time_s);
std::string campaign_markdown(const nlohmann::json& campaign);

// The drawn scenario YAML as JSON (numbers, booleans and null as such, the rest strings).
nlohmann::json yaml_text_to_json(const std::string& yaml_text);

}  // namespace hitch::hil::campaign
