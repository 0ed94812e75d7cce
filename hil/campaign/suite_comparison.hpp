#pragma once
// `hitch demo`'s suite part: the scenario suite (hil/scenarios/suite/) run as a campaign grid
// (hil/campaign/campaign.hpp) over scenarios x plants x {cooperative, decentralized}, and the
// table of the measured tracking beside the paper's cooperation gap (/work/shared/paper/NOTES.md,
// "Results to beat"): per scenario the mean error per body on straights and curves for both
// sets, how much better the cooperative set is, and whether that reproduces the paper's gap.
#include <string>
#include <vector>

namespace hitch::hil::campaign {

struct SuiteOptions {
  std::string suite_dir;  // hil/scenarios/suite
  std::vector<std::string> scenarios;  // file stems in suite_dir
  std::vector<std::string> plants = {"dynamic"};
  std::string out_dir = "out/demo/suite";
  std::string executable = "/proc/self/exe";
  int jobs = 2;
};

// The representative subset `hitch demo` runs by default (one of each kind of curve in the
// suite: the paper path at 2 m/s, the tightest headland, the S-bend, the soil patch on a curve,
// the cross slope and the loaded trailer at 3 m/s, where the drawbar pushes the tractor most), and
// every scenario of the suite.
std::vector<std::string> representative_suite_scenarios();
std::vector<std::string> all_suite_scenarios();

struct BodyFigures {
  double straight_mean_m = 0.0;
  double straight_max_m = 0.0;
  double curve_mean_m = 0.0;
  double curve_max_m = 0.0;
};

struct SuiteRow {
  std::string scenario;
  std::string plant;
  std::string controller;
  BodyFigures tractor;
  BodyFigures trailer;
  // Empty when the run drove the whole path; else why and when it stopped before the end
  // ("jackknife at 14.6 s"), and the row is not compared.
  std::string stopped_early;
};

struct SuiteComparison {
  int exit_code = 0;  // 0 every run completed, 2 bad options or scenarios, 1 a run failed
  std::vector<std::string> errors;
  std::vector<SuiteRow> rows;  // in the grid's order: scenario, plant, then controller
  int runs = 0;
  int unsafe = 0;
  double wall_time_s = 0.0;
  std::string campaign_dir;
};

SuiteComparison compare_on_suite(const SuiteOptions& options);

// (decentralized - cooperative) / decentralized: positive when cooperation helps.
double cooperation_gain(double cooperative_m, double decentralized_m) noexcept;

// The verdict for one scenario and plant from the gains on straights and curves of both bodies,
// against the paper's (its straights: 58 % and 41 % better): "reproduces", "smaller", "none" or
// "worse" (the wording is in the .cpp).
std::string cooperation_verdict(double straight_gain_tractor, double straight_gain_trailer, double curve_gain_tractor,
                                double curve_gain_trailer);

std::string suite_table(const SuiteComparison& comparison, const SuiteOptions& options);

}  // namespace hitch::hil::campaign
