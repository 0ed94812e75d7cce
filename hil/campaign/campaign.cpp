#include "hil/campaign/campaign.hpp"

#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/json_access.hpp"
#include "hil/campaign/process_pool.hpp"
#include "hil/campaign/scenario_draw.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kErrorsShown = 10;

std::string run_dir(int index) { return fmt::format("runs/{:04d}", index); }

bool write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  return static_cast<bool>(out);
}

// Every drawn scenario must load alone, as `hitch hil run` will load it.
bool check_drawn(const CampaignSpec& spec, const std::vector<DrawnRun>& runs, const fs::path& out_dir,
                 CampaignOutcome& outcome) {
  for (const auto& run : runs) {
    const std::string file = (out_dir / run_dir(run.index) / "scenario.yaml").string();
    const auto loaded = load_scenario_text(run.scenario_yaml, file);
    for (const auto& e : loaded.errors) {
      if (outcome.errors.size() == kErrorsShown) break;
      outcome.errors.push_back(fmt::format("{}:0: {}: run {} drew a scenario that hitch hil run refuses: {}", spec.file,
                                           spec.is_grid ? "grid" : "faults.kinds", run.index, e.to_string()));
    }
  }
  return outcome.errors.empty();
}

RunResult collect(const DrawnRun& run, const ChildResult& child, const fs::path& out_dir) {
  RunResult r;
  r.run = &run;
  r.dir = run_dir(run.index);
  r.child = child;
  if (!child.started || !child.exited || child.exit_code != 0) {
    r.incomplete_reason = "hitch hil run: " + child.describe();
    return r;
  }
  const fs::path summary_file = out_dir / r.dir / "summary.json";
  std::ifstream in(summary_file);
  nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.is_object()) {
    r.incomplete_reason = "exit 0 but " + summary_file.string() + " is missing or not JSON";
  } else if (!flag_at(summary, {"completed"})) {
    r.incomplete_reason = "summary.json says completed: false";
  } else {
    r.summary = std::move(summary);
  }
  return r;
}

}  // namespace

CampaignOutcome run_campaign(const std::string& spec_file, const CampaignOptions& options,
                             const std::function<void(const Progress&)>& on_progress) {
  CampaignOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  const SpecLoad load = load_campaign_file(spec_file);
  if (!load.ok()) {
    for (const auto& e : load.errors) outcome.errors.push_back(e.to_string());
    outcome.exit_code = 2;
    return outcome;
  }
  const CampaignSpec& spec = *load.spec;
  if (const auto base = load_scenario_file(spec.base_file); !base.ok()) {
    for (const auto& e : base.errors) outcome.errors.push_back(e.to_string());
    outcome.exit_code = 2;
    return outcome;
  }
  const DrawOutcome drawn = draw_runs(spec);
  if (!drawn.error.empty()) {
    outcome.errors.push_back(drawn.error);
    outcome.exit_code = 2;
    return outcome;
  }
  const fs::path out_dir = options.out_dir;
  if (!check_drawn(spec, drawn.runs, out_dir, outcome)) {
    outcome.exit_code = 2;
    return outcome;
  }

  std::vector<ChildJob> jobs;
  for (const auto& run : drawn.runs) {
    const fs::path dir = out_dir / run_dir(run.index);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !write_text(dir / "scenario.yaml", run.scenario_yaml)) {
      outcome.errors.push_back("cannot write " + (dir / "scenario.yaml").string());
      outcome.exit_code = 1;
      return outcome;
    }
    jobs.push_back({{options.executable, "hil", "run", "--scenario", (dir / "scenario.yaml").string(), "--out",
                     dir.string(), "--no-plots", "--keep-logs", spec.keep_logs},
                    (dir / "hitch.log").string()});
  }

  std::vector<RunResult> results(drawn.runs.size());
  Progress progress;
  progress.total = static_cast<int>(jobs.size());
  PoolOptions pool;
  pool.jobs = options.jobs < 1 ? 1 : options.jobs;
  pool.time_limit_s = options.run_time_limit_s;
  run_children(jobs, pool, [&](std::size_t index, const ChildResult& child) {
    results[index] = collect(drawn.runs[index], child, out_dir);
    const RunResult& r = results[index];
    const bool unsafe = !r.summary || flag_at(*r.summary, {"safety", "unsafe"});
    ++progress.done;
    progress.incomplete += r.summary ? 0 : 1;
    progress.unsafe += unsafe ? 1 : 0;
    progress.last_index = drawn.runs[index].index;
    progress.last_completed = r.summary.has_value();
    progress.last_unsafe = unsafe;
    progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (on_progress) on_progress(progress);
  });

  const double wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json campaign = campaign_json(spec, results, pool.jobs, wall_time_s);
  outcome.json_path = (out_dir / "campaign.json").string();
  outcome.markdown_path = (out_dir / "campaign.md").string();
  if (!write_text(outcome.json_path, campaign.dump(1) + "\n") ||
      !write_text(outcome.markdown_path, campaign_markdown(campaign))) {
    outcome.errors.push_back("cannot write " + outcome.json_path + " or " + outcome.markdown_path);
    outcome.exit_code = 1;
    return outcome;
  }
  outcome.runs = campaign["aggregates"]["runs"].get<int>();
  outcome.completed = campaign["aggregates"]["completed"].get<int>();
  outcome.unsafe = campaign["aggregates"]["unsafe"].get<int>();
  return outcome;
}

}  // namespace hitch::hil::campaign
