#pragma once
// `hitch campaign run` (specs/hil-interface.md, Campaigns): loads the spec, draws every run's
// scenario, checks each with the scenario loader, writes DIR/runs/NNNN/scenario.yaml, runs them
// as child processes of the hitch binary (`EXE hil run --scenario S --out DIR/runs/NNNN
// --no-plots`, its output in DIR/runs/NNNN/hitch.log), at most `jobs` at a time, and writes
// DIR/campaign.json and DIR/campaign.md. A run that crashes, fails or hangs past the time limit
// is recorded as incomplete; the campaign goes on.
#include <functional>
#include <string>
#include <vector>

#include "hil/campaign/campaign_spec.hpp"

namespace hitch::hil::campaign {

struct CampaignOptions {
  std::string out_dir;
  std::string executable = "/proc/self/exe";  // the hitch binary the runs are started from
  int jobs = 1;
  double run_time_limit_s = 600.0;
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
  int exit_code = 0;            // 0 ran (unsafe or incomplete runs are data), 2 invalid spec, 1 failed
  std::vector<std::string> errors;  // file:line: key: message, or why hitch failed
  std::string json_path;
  std::string markdown_path;
  int runs = 0;
  int completed = 0;
  int unsafe = 0;
};

CampaignOutcome run_campaign(const std::string& spec_file, const CampaignOptions& options,
                             const std::function<void(const Progress&)>& on_progress);

}  // namespace hitch::hil::campaign
