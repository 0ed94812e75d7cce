#pragma once
// campaign.json and campaign.md of a campaign (docs/hil-interface.md, Campaigns): every run's
// seed, drawn scenario, exit and summary, and the aggregates: runs, completed, unsafe (a run
// that did not complete is unsafe, rule 5 of the spec), unsafe reasons, detection latency per
// fault kind (detected_at_s - at_s over the completed runs; p50 and p99 nearest-rank, max) and
// the modes each fault kind led to (its `response`); for a grid, per combination of the axes:
// unsafe runs, mean and max tracking error, the most severe mode reached, detection latency.
// campaign.md is written from campaign.json, so the two never disagree.
//
// campaign.json is built in two steps so that a campaign run on one machine and one merged from
// shards (campaign_merge.hpp) are the same bytes: each run's record (run_record), then the
// header (what the spec alone decides) and the aggregates over the records
// (campaign_from_records). A shard's shard.json is the same document over its own runs.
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

// What the spec alone decides: schema, name, spec, base, seed, kind, runs_planned, identity
// (spec_sha256, base_sha256, draws_sha256: campaign_identity.hpp) and for a grid its fault, axes,
// repeat and the values of each combination (`points`).
nlohmann::json campaign_header(const CampaignSpec& spec, const nlohmann::json& identity);
// The header back from a campaign.json or shard.json.
nlohmann::json header_of(const nlohmann::json& campaign);

// One run's entry of campaign.json's `runs`.
nlohmann::json run_record(const RunResult& result, bool is_grid);

// Where and how the runs ran: the only fields that differ between a campaign run on one machine
// and the same campaign merged from shards (besides each run's wall_time_s).
struct Execution {
  int jobs = 1;
  double wall_time_s = 0.0;
  nlohmann::json hosts = nlohmann::json::array();   // host names
  nlohmann::json shards = nlohmann::json::array();  // merged: per shard {shard, host, jobs, wall_time_s}
};

// state: "complete", "running" (a checkpoint while runs go on) or "interrupted".
nlohmann::json campaign_from_records(const nlohmann::json& header, nlohmann::json records, const std::string& state,
                                     const Execution& execution);
// Every key that depends on where and when the campaign ran removed: jobs, wall_time_s and
// execution; each run's wall_time_s, and in its summary wall_time_s and the measured solve times
// (solver.*.*_us). What is left must be equal between a local run and a merge of its shards.
nlohmann::json without_execution(nlohmann::json campaign);

nlohmann::json campaign_json(const CampaignSpec& spec, const std::vector<RunResult>& results, int jobs,
                             double wall_time_s);
std::string campaign_markdown(const nlohmann::json& campaign);

// The drawn scenario YAML as JSON (numbers, booleans and null as such, the rest strings).
nlohmann::json yaml_text_to_json(const std::string& yaml_text);

}  // namespace hitch::hil::campaign
