#pragma once
// `hitch campaign run` (docs/hil-interface.md, Campaigns): loads the spec, draws every run's
// scenario, checks each with the scenario loader, writes DIR/runs/NNNN/scenario.yaml, runs them
// as child processes of the hitch binary (`EXE hil run --scenario S --out DIR/runs/NNNN
// --no-plots`, its output in DIR/runs/NNNN/hitch.log), at most `jobs` at a time, and writes
// DIR/campaign.json and DIR/campaign.md. A run that crashes, fails or hangs past the time limit
// is recorded as incomplete; the campaign goes on.
//
// With a shard K/N only the runs k with k mod N = K run and DIR/shard.json is written instead
// (campaign_shard.hpp; combined by campaign_merge.hpp). While runs go on the file is rewritten
// as a checkpoint (state "running") every few seconds; when `stop` is set (SIGINT/SIGTERM) the
// runs in progress are stopped, the finished ones kept, and the file written with state
// "interrupted"; resume_campaign runs what is left.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hil/campaign/campaign_shard.hpp"
#include "hil/campaign/campaign_spec.hpp"

namespace hitch::hil::campaign {

struct CampaignOptions {
  std::string out_dir;
  std::string executable = "/proc/self/exe";  // the hitch binary the runs are started from
  int jobs = 1;
  double run_time_limit_s = 600.0;
  std::optional<Shard> shard;
  const std::atomic<int>* stop = nullptr;  // set to the signal's number to stop
  double checkpoint_interval_s = 2.0;
};

struct Progress {
  int done = 0;
  int total = 0;
  int incomplete = 0;
  int unsafe = 0;
  int last_index = 0;
  bool last_completed = false;
  bool last_unsafe = false;
  double elapsed_s = 0.0;
};

struct CampaignOutcome {
  // 0 ran (unsafe or incomplete runs are data), 2 invalid spec or partial campaign, 1 failed,
  // 128 + the signal when stopped (130 SIGINT, 143 SIGTERM).
  int exit_code = 0;
  std::vector<std::string> errors;  // file:line: key: message, or why hitch failed
  std::string json_path;
  std::string markdown_path;  // empty for a shard
  bool interrupted = false;
  int runs = 0;  // finished
  int runs_planned = 0;
  int completed = 0;
  int unsafe = 0;
};

CampaignOutcome run_campaign(const std::string& spec_file, const CampaignOptions& options,
                             const std::function<void(const Progress&)>& on_progress);

// Loads the spec and its base scenario and draws every run, as run_campaign does first, without
// running anything: exit_code 2 and the errors when it would refuse.
CampaignOutcome check_campaign(const std::string& spec_file);

// Finishes the campaign or shard in options.out_dir (its campaign.json or shard.json names the
// spec and shard): the runs it has are kept, the others run. Refused (exit 2) when the spec or
// its base scenario changed since.
CampaignOutcome resume_campaign(const CampaignOptions& options, const std::function<void(const Progress&)>& on_progress);

}  // namespace hitch::hil::campaign
