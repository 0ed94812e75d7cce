#pragma once
// `hitch demo`'s HIL part: one scenario run once per controller set (cooperative cDiNMPC +
// iDiNMPC, centralized, decentralized), the runs in parallel as child processes of the hitch
// binary, each into OUT/<controller>/ with its scenario.yaml (the base with `controller`
// replaced), path.csv and PNG plots, and the tracking figures beside the paper's
// (/work/shared/paper/NOTES.md, "Results to beat").
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hitch::hil::campaign {

struct ComparisonOptions {
  std::string scenario_file;
  std::string out_dir = "out/demo";
  std::string executable = "/proc/self/exe";
  std::vector<std::string> controllers = {"cooperative", "centralized", "decentralized"};
  int jobs = 3;
  bool plots = true;
  double run_time_limit_s = 600.0;
};

struct ControllerRun {
  std::string controller;
  std::string dir;
  std::string run_error;                 // empty when the run completed
  std::string plot_error;                // empty when the plots were written (or not asked for)
  std::optional<nlohmann::json> summary;
  double wall_time_s = 0.0;
};

struct ComparisonOutcome {
  int exit_code = 0;  // 0 every run completed, 2 invalid scenario, 1 a run or the set-up failed
  std::vector<std::string> errors;
  std::vector<ControllerRun> runs;
  double wall_time_s = 0.0;
};

ComparisonOutcome compare_controllers(const ComparisonOptions& options);

// The table `hitch demo` prints: per controller the mean Euclidean error on straights and
// curves per body, the paper's figure beside it where the paper gives one, then safety, modes
// and solver times.
std::string comparison_table(const ComparisonOutcome& outcome, const std::string& scenario_file);

// hil/scenarios/paper-default.yaml: under the working folder if it is there, else in the
// source tree this binary was built from.
std::string default_paper_scenario();

}  // namespace hitch::hil::campaign
