#include "hil/campaign/controller_comparison.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "contracts/path/path.hpp"
#include "hil/campaign/json_access.hpp"
#include "hil/campaign/process_pool.hpp"
#include "hil/report/path_csv.hpp"
#include "hil/report/plots.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Kayacan et al. 2014, section 5 (NOTES.md "Results to beat"): mean Euclidean error [cm].
struct PaperFigures {
  const char* controller;
  const char* label;
  std::optional<double> straight_tractor_cm, straight_trailer_cm, curve_tractor_cm, curve_trailer_cm;
};
const PaperFigures kPaper[] = {
    {"cooperative", "distributed cDiNMPC + iDiNMPC", 3.33, 3.22, 36.20, 28.65},
    {"centralized", "CeNMPC (no figure printed)", std::nullopt, std::nullopt, std::nullopt, std::nullopt},
    {"decentralized", "decentralized", 7.95, 5.42, std::nullopt, std::nullopt},
};

std::string cm(std::optional<double> metres) { return metres ? fmt::format("{:.2f}", 100.0 * *metres) : "-"; }
std::string cm_figure(std::optional<double> centimetres) { return centimetres ? fmt::format("{:.2f}", *centimetres) : "-"; }

void read_summary(ControllerRun& run) {
  std::ifstream in(fs::path(run.dir) / "summary.json");
  json summary = json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.is_object()) {
    run.run_error = "summary.json missing or not JSON in " + run.dir;
  } else {
    run.summary = std::move(summary);
  }
}

}  // namespace

std::string default_paper_scenario() {
  const fs::path relative = "hil/scenarios/paper-default.yaml";
  std::error_code ec;
  if (fs::is_regular_file(relative, ec)) return relative.string();
  return (fs::path(HITCH_CAMPAIGN_SOURCE_ROOT) / relative).string();
}

ComparisonOutcome compare_controllers(const ComparisonOptions& options) {
  ComparisonOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  const ScenarioLoad loaded = load_scenario_file(options.scenario_file);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) outcome.errors.push_back(e.to_string());
    outcome.exit_code = 2;
    return outcome;
  }
  YAML::Node base = YAML::LoadFile(options.scenario_file);
  std::vector<ChildJob> jobs;
  for (const auto& controller : options.controllers) {
    ControllerRun run;
    run.controller = controller;
    run.dir = (fs::path(options.out_dir) / controller).string();
    std::error_code ec;
    fs::create_directories(run.dir, ec);
    YAML::Node doc = YAML::Clone(base);
    doc["controller"] = controller;
    YAML::Emitter emitted;
    emitted << doc;
    const std::string scenario = (fs::path(run.dir) / "scenario.yaml").string();
    std::ofstream out(scenario);
    out << "# " << options.scenario_file << " with controller: " << controller << " (hitch demo)\n"
        << emitted.c_str() << '\n';
    if (ec || !out) {
      outcome.errors.push_back("cannot write " + scenario);
      outcome.exit_code = 1;
      return outcome;
    }
    jobs.push_back({{options.executable, "hil", "run", "--scenario", scenario, "--out", run.dir, "--no-plots"},
                    (fs::path(run.dir) / "hitch.log").string()});
    outcome.runs.push_back(std::move(run));
  }

  const auto results = run_children(jobs, {options.jobs, options.run_time_limit_s}, nullptr);
  for (std::size_t i = 0; i < results.size(); ++i) {
    ControllerRun& run = outcome.runs[i];
    run.wall_time_s = results[i].wall_time_s;
    if (!results[i].exited || results[i].exit_code != 0) {
      run.run_error = "hitch hil run: " + results[i].describe() + " (see " + jobs[i].log_path + ")";
    } else {
      read_summary(run);
    }
  }

  if (options.plots) {
    std::string path_error;
    const auto path = reference::Path::create(loaded.scenario->path_start, loaded.scenario->segments, path_error);
    std::vector<std::thread> plotters;
    for (auto& run : outcome.runs) {
      if (!run.summary) continue;
      if (!path) {
        run.plot_error = "path: " + path_error;
        continue;
      }
      plotters.emplace_back([&run, &path] {
        if (write_path_csv(run.dir, *path, run.plot_error)) write_run_plots(run.dir, run.plot_error);
      });
    }
    for (auto& plotter : plotters) plotter.join();
  }
  for (const auto& run : outcome.runs) {
    if (!run.run_error.empty()) outcome.errors.push_back(run.controller + ": " + run.run_error);
    if (!run.plot_error.empty()) outcome.errors.push_back(run.controller + " plots: " + run.plot_error);
    if (!run.run_error.empty() || !run.plot_error.empty()) outcome.exit_code = 1;
  }
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

std::string comparison_table(const ComparisonOutcome& outcome, const std::string& scenario_file) {
  std::string t = fmt::format("hitch demo: {} in the HIL, {} controller set(s) in parallel, {:.1f} s wall time\n\n",
                              scenario_file, outcome.runs.size(), outcome.wall_time_s);
  t += "mean Euclidean error [cm]                   straight lines       curves\n";
  t += "                                            tractor trailer   tractor trailer\n";
  for (const auto& run : outcome.runs) {
    for (const auto& paper : kPaper) {
      if (run.controller != paper.controller) continue;
      t += fmt::format("  paper: {:<35} {:>7} {:>7}   {:>7} {:>7}\n", paper.label, cm_figure(paper.straight_tractor_cm),
                       cm_figure(paper.straight_trailer_cm), cm_figure(paper.curve_tractor_cm),
                       cm_figure(paper.curve_trailer_cm));
    }
    if (!run.summary) {
      t += fmt::format("  hitch: {:<35} did not complete: {}\n", run.controller, run.run_error);
      continue;
    }
    const json& s = *run.summary;
    t += fmt::format("  hitch: {:<35} {:>7} {:>7}   {:>7} {:>7}\n", run.controller,
                     cm(number_at(s, {"tracking", "tractor", "straight", "mean_m"})),
                     cm(number_at(s, {"tracking", "trailer", "straight", "mean_m"})),
                     cm(number_at(s, {"tracking", "tractor", "curve", "mean_m"})),
                     cm(number_at(s, {"tracking", "trailer", "curve", "mean_m"})));
  }
  t += "\nrun            unsafe  max error [cm]  final mode  sim [s]  wall [s]  solver median / p99 / max [us]\n";
  for (const auto& run : outcome.runs) {
    if (!run.summary) continue;
    const json& s = *run.summary;
    std::string solvers;
    if (const json* solver = json_at(s, {"solver"}); solver != nullptr && solver->is_object()) {
      for (const auto& [name, times] : solver->items()) {
        solvers += fmt::format("{}{} {:.0f} / {:.0f} / {:.0f}", solvers.empty() ? "" : ", ", name,
                               number_at(times, {"median_us"}).value_or(0.0), number_at(times, {"p99_us"}).value_or(0.0),
                               number_at(times, {"max_us"}).value_or(0.0));
      }
    }
    const bool unsafe = flag_at(s, {"safety", "unsafe"});
    t += fmt::format("  {:<13} {:<6}  {:>14}  {:<10}  {:>7.1f}  {:>8.2f}  {}\n", run.controller, unsafe ? "yes" : "no",
                     cm(number_at(s, {"safety", "max_error_m"})), string_at(s, {"final_mode"}, "?"),
                     number_at(s, {"sim_time_s"}).value_or(0.0), number_at(s, {"wall_time_s"}).value_or(0.0), solvers);
  }
  t += "\nThe paper's feedback times (2.26 GHz Core 2 Quad, one core): cDiNMPC about 7 ms, iDiNMPC about 3 ms.\n";
  t += "Plots and summaries: ";
  for (const auto& run : outcome.runs) t += run.dir + "/ ";
  t += "\n";
  return t;
}

}  // namespace hitch::hil::campaign
