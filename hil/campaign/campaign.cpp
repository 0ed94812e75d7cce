#include "hil/campaign/campaign.hpp"

#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>

#include "hil/campaign/campaign_files.hpp"
#include "hil/campaign/campaign_identity.hpp"
#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/json_access.hpp"
#include "hil/campaign/process_pool.hpp"
#include "hil/campaign/scenario_draw.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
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
  json summary = json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.is_object()) {
    r.incomplete_reason = "exit 0 but " + summary_file.string() + " is missing or not JSON";
  } else if (!flag_at(summary, {"completed"})) {
    r.incomplete_reason = "summary.json says completed: false";
  } else {
    r.summary = std::move(summary);
  }
  return r;
}

std::string absolute_path(const std::string& path) {
  return path.empty() ? path : fs::absolute(path).lexically_normal().string();
}

struct Prepared {
  CampaignSpec spec;
  std::vector<DrawnRun> runs;
  json identity;
};

// Spec, base scenario and draws, each checked; nullopt (outcome holds the errors, exit 2) if not.
std::optional<Prepared> prepare(const std::string& spec_file, const fs::path& out_dir, CampaignOutcome& outcome) {
  outcome.exit_code = 2;
  const SpecLoad load = load_campaign_file(spec_file);
  if (!load.ok()) {
    for (const auto& e : load.errors) outcome.errors.push_back(e.to_string());
    return std::nullopt;
  }
  Prepared prepared{*load.spec, {}, {}};
  if (const auto base = load_scenario_file(prepared.spec.base_file); !base.ok()) {
    for (const auto& e : base.errors) outcome.errors.push_back(e.to_string());
    return std::nullopt;
  }
  DrawOutcome drawn = draw_runs(prepared.spec);
  if (!drawn.error.empty()) {
    outcome.errors.push_back(drawn.error);
    return std::nullopt;
  }
  if (!check_drawn(prepared.spec, drawn.runs, out_dir, outcome)) return std::nullopt;
  // Absolute, so that a local run and a merge of shards started elsewhere name the same files.
  prepared.spec.file = absolute_path(prepared.spec.file);
  prepared.spec.base_file = absolute_path(prepared.spec.base_file);
  prepared.runs = std::move(drawn.runs);
  prepared.identity = campaign_identity(prepared.spec, prepared.runs);
  outcome.exit_code = 0;
  return prepared;
}

// What an earlier, interrupted session of the same campaign left: its finished runs and times.
struct Earlier {
  json records = json::array();
  double wall_time_s = 0.0;
  json hosts = json::array();
};

json with_host(json hosts, const std::string& host) {
  for (const auto& h : hosts) {
    if (h == host) return hosts;
  }
  hosts.push_back(host);
  return hosts;
}

CampaignOutcome execute(const Prepared& prepared, const CampaignOptions& options, const Earlier& earlier,
                        const std::function<void(const Progress&)>& on_progress) {
  CampaignOutcome outcome;
  const auto start = Clock::now();
  const CampaignSpec& spec = prepared.spec;
  const fs::path out_dir = options.out_dir;
  json header = campaign_header(spec, prepared.identity);
  if (options.shard) {
    header["schema"] = kShardSchema;
    header["shard"] = {{"index", options.shard->index}, {"count", options.shard->count}};
  }
  outcome.json_path = (out_dir / (options.shard ? kShardFile : kCampaignFile)).string();
  if (!options.shard) outcome.markdown_path = (out_dir / "campaign.md").string();

  std::set<int> done;
  for (const auto& record : earlier.records) done.insert(static_cast<int>(number_at(record, {"index"}).value_or(-1)));
  std::vector<const DrawnRun*> todo;
  int selected = 0;
  for (const auto& run : prepared.runs) {
    if (options.shard && !options.shard->holds(run.index)) continue;
    ++selected;
    if (done.count(run.index) == 0) todo.push_back(&run);
  }
  outcome.runs_planned = selected;

  std::vector<ChildJob> jobs;
  for (const DrawnRun* run : todo) {
    const fs::path dir = out_dir / run_dir(run->index);
    std::error_code ec;
    fs::remove_all(dir, ec);  // what a run stopped half-way left
    fs::create_directories(dir, ec);
    if (ec || !write_text(dir / "scenario.yaml", run->scenario_yaml)) {
      outcome.errors.push_back("cannot write " + (dir / "scenario.yaml").string());
      outcome.exit_code = 1;
      return outcome;
    }
    jobs.push_back({{options.executable, "hil", "run", "--scenario", (dir / "scenario.yaml").string(), "--out",
                     dir.string(), "--no-plots", "--keep-logs", spec.keep_logs},
                    (dir / "hitch.log").string()});
  }

  json records = earlier.records;
  PoolOptions pool;
  pool.jobs = options.jobs < 1 ? 1 : options.jobs;
  pool.time_limit_s = options.run_time_limit_s;
  pool.stop = options.stop;
  const std::string host = host_name();
  const auto document = [&](const std::string& state) {
    Execution execution;
    execution.jobs = pool.jobs;
    execution.wall_time_s = earlier.wall_time_s + std::chrono::duration<double>(Clock::now() - start).count();
    execution.hosts = with_host(earlier.hosts, host);
    if (options.shard) {
      execution.shards.push_back({{"shard", options.shard->to_string()},
                                  {"host", host},
                                  {"jobs", pool.jobs},
                                  {"wall_time_s", execution.wall_time_s}});
    }
    return campaign_from_records(header, records, state, execution);
  };

  Progress progress;
  progress.total = selected;
  progress.done = static_cast<int>(records.size());
  for (const auto& record : records) {
    progress.incomplete += flag_at(record, {"completed"}) ? 0 : 1;
    progress.unsafe += flag_at(record, {"unsafe"}) ? 1 : 0;
  }
  auto last_checkpoint = Clock::now();
  run_children(jobs, pool, [&](std::size_t index, const ChildResult& child) {
    if (child.interrupted) return;  // stopped by the signal: not a result, resumed later
    const DrawnRun& run = *todo[index];
    const RunResult r = collect(run, child, out_dir);
    records.push_back(run_record(r, spec.is_grid));
    const bool unsafe = !r.summary || flag_at(*r.summary, {"safety", "unsafe"});
    ++progress.done;
    progress.incomplete += r.summary ? 0 : 1;
    progress.unsafe += unsafe ? 1 : 0;
    progress.last_index = run.index;
    progress.last_completed = r.summary.has_value();
    progress.last_unsafe = unsafe;
    progress.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (on_progress) on_progress(progress);
    if (std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >= options.checkpoint_interval_s) {
      write_file_atomically(outcome.json_path, document("running").dump(1) + "\n");
      last_checkpoint = Clock::now();
    }
  });

  const int signal = options.stop != nullptr ? options.stop->load() : 0;
  outcome.interrupted = static_cast<int>(records.size()) < selected;
  const json campaign = document(outcome.interrupted ? "interrupted" : "complete");
  if (!write_file_atomically(outcome.json_path, campaign.dump(1) + "\n") ||
      (!outcome.markdown_path.empty() && !write_file_atomically(outcome.markdown_path, campaign_markdown(campaign)))) {
    outcome.errors.push_back("cannot write " + outcome.json_path +
                             (outcome.markdown_path.empty() ? "" : " or " + outcome.markdown_path));
    outcome.exit_code = 1;
    return outcome;
  }
  outcome.runs = campaign["aggregates"]["runs"].get<int>();
  outcome.completed = campaign["aggregates"]["completed"].get<int>();
  outcome.unsafe = campaign["aggregates"]["unsafe"].get<int>();
  if (signal != 0) outcome.exit_code = 128 + signal;
  return outcome;
}

}  // namespace

CampaignOutcome run_campaign(const std::string& spec_file, const CampaignOptions& options,
                             const std::function<void(const Progress&)>& on_progress) {
  CampaignOutcome outcome;
  const auto prepared = prepare(spec_file, options.out_dir, outcome);
  if (!prepared) return outcome;
  return execute(*prepared, options, Earlier{}, on_progress);
}

CampaignOutcome check_campaign(const std::string& spec_file) {
  CampaignOutcome outcome;
  const auto prepared = prepare(spec_file, "DIR", outcome);
  if (prepared) outcome.runs_planned = prepared->spec.run_count();
  return outcome;
}

CampaignOutcome resume_campaign(const CampaignOptions& options, const std::function<void(const Progress&)>& on_progress) {
  CampaignOutcome outcome;
  outcome.exit_code = 2;
  const fs::path dir = options.out_dir;
  const bool is_shard = fs::exists(dir / kShardFile);
  const std::string file = (dir / (is_shard ? kShardFile : kCampaignFile)).string();
  const JsonFile read = read_json_file(file);
  if (!read.json) {
    outcome.errors.push_back(read.error + " (nothing to resume in " + dir.string() + ")");
    return outcome;
  }
  const json& partial = *read.json;
  if (const std::string problem = schema_problem(partial, is_shard ? kShardSchema : "hitch.hil.campaign/1");
      !problem.empty()) {
    outcome.errors.push_back(file + ": " + problem);
    return outcome;
  }
  CampaignOptions resumed = options;
  if (is_shard) {
    std::string error;
    resumed.shard = parse_shard(fmt::format("{}/{}", number_at(partial, {"shard", "index"}).value_or(-1),
                                              number_at(partial, {"shard", "count"}).value_or(0)),
                                error);
    if (!resumed.shard) {
      outcome.errors.push_back(file + ": shard: " + error);
      return outcome;
    }
  }
  const std::string spec_file = string_at(partial, {"spec"}, "");
  const auto prepared = prepare(spec_file, dir, outcome);
  if (!prepared) return outcome;
  const json* identity = json_at(partial, {"identity"});
  if (identity == nullptr || *identity != prepared->identity) {
    outcome.exit_code = 2;
    outcome.errors.push_back(fmt::format("{}: identity: the spec {} or its base scenario changed since this campaign "
                                         "started (its draws differ); run the changed spec into another folder",
                                         file, spec_file));
    return outcome;
  }
  Earlier earlier;
  if (const json* runs = json_at(partial, {"runs"}); runs != nullptr && runs->is_array()) earlier.records = *runs;
  earlier.wall_time_s = number_at(partial, {"wall_time_s"}).value_or(0.0);
  if (const json* hosts = json_at(partial, {"execution", "hosts"}); hosts != nullptr && hosts->is_array()) {
    earlier.hosts = *hosts;
  }
  return execute(*prepared, resumed, earlier, on_progress);
}

}  // namespace hitch::hil::campaign
