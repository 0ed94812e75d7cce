// `hitch campaign run|merge|status|slurm|diff` (docs/hil-interface.md, Campaigns; docs/campaigns.md):
// many HIL runs drawn from a spec, each a child process of this binary, on one machine, as
// shards, or as a Slurm job array. Exit 0 when the campaign ran (unsafe or incomplete runs are
// data), 2 for invalid input (file:line: key: message, or the file named), 1 when hitch itself
// failed, 130/143 when stopped by SIGINT/SIGTERM (finished runs kept; --resume finishes).
// Logic: hil/campaign/.
#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hil/campaign/campaign.hpp"
#include "hil/campaign/campaign_files.hpp"
#include "hil/campaign/campaign_merge.hpp"
#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/campaign_slurm.hpp"
#include "hil/campaign/campaign_status.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

namespace campaign = hitch::hil::campaign;

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");

extern "C" void on_campaign_signal(int signal) {
  int none = 0;
  stop_signal.compare_exchange_strong(none, signal);  // the first signal decides the exit status
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_campaign_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

struct RunArguments {
  std::string spec;
  std::string out;
  std::string shard;
  std::string resume;
  int jobs = 0;
  double run_time_limit_s = 600.0;
};

// One line redrawn in place on a terminal; a line per finished run otherwise (logs, CI).
void print_progress(const campaign::Progress& p, bool terminal) {
  if (terminal) {
    constexpr int kWidth = 40;
    const int filled = p.total > 0 ? p.done * kWidth / p.total : kWidth;
    const double eta_s = p.done > 0 ? p.elapsed_s / p.done * (p.total - p.done) : 0.0;
    fmt::print("\r[{:#<{}}{:.<{}}] {}/{} runs, {} unsafe, {} incomplete, {:.0f} s, about {:.0f} s left ", "", filled, "",
               kWidth - filled, p.done, p.total, p.unsafe, p.incomplete, p.elapsed_s, eta_s);
    if (p.done == p.total) fmt::print("\n");
  } else {
    fmt::print("run {:04d} {} ({}/{} done, {:.1f} s)\n", p.last_index,
               !p.last_completed ? "INCOMPLETE" : (p.last_unsafe ? "unsafe" : "safe"), p.done, p.total, p.elapsed_s);
  }
  std::fflush(stdout);
}

int default_jobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return static_cast<int>(cores > 0 ? cores : 1);
}

int run(const RunArguments& args) {
  campaign::CampaignOptions options;
  options.jobs = args.jobs > 0 ? args.jobs : default_jobs();
  options.run_time_limit_s = args.run_time_limit_s;
  options.stop = &stop_signal;
  if (args.resume.empty() && (args.spec.empty() || args.out.empty())) {
    fmt::print(stderr, "hitch campaign run: --spec and --out are required (or --resume DIR)\n");
    return 2;
  }
  if (!args.resume.empty() && (!args.spec.empty() || !args.shard.empty() || !args.out.empty())) {
    fmt::print(stderr, "hitch campaign run: --resume DIR takes the spec, shard and output folder from DIR's files\n");
    return 2;
  }
  if (!args.shard.empty()) {
    std::string error;
    options.shard = campaign::parse_shard(args.shard, error);
    if (!options.shard) {
      fmt::print(stderr, "hitch campaign run: {}\n", error);
      return 2;
    }
  }
  options.out_dir = args.resume.empty() ? args.out : args.resume;
  const bool terminal = ::isatty(STDOUT_FILENO) == 1;
  const auto on_progress = [terminal](const campaign::Progress& p) { print_progress(p, terminal); };
  install_stop_handlers();
  const auto outcome = args.resume.empty() ? campaign::run_campaign(args.spec, options, on_progress)
                                           : campaign::resume_campaign(options, on_progress);
  if (terminal) fmt::print("\n");
  for (const auto& e : outcome.errors) fmt::print(stderr, "{}\n", e);
  if (outcome.exit_code == 1 || outcome.exit_code == 2) return outcome.exit_code;
  if (outcome.interrupted) {
    fmt::print(stderr, "interrupted by {}: {} of {} runs finished, kept in {}; `hitch campaign run --resume {}` runs the "
                       "other {}\n",
               strsignal(stop_signal.load()), outcome.runs, outcome.runs_planned, outcome.json_path, options.out_dir,
               outcome.runs_planned - outcome.runs);
  } else {
    fmt::print("{} runs, {} completed, {} unsafe\n{}\n", outcome.runs, outcome.completed, outcome.unsafe, outcome.json_path);
    if (!outcome.markdown_path.empty()) fmt::print("{}\n", outcome.markdown_path);
  }
  return outcome.exit_code;
}

int merge(const std::string& out, const std::vector<std::string>& shards) {
  const auto outcome = campaign::merge_shards(out, shards);
  for (const auto& e : outcome.errors) fmt::print(stderr, "{}\n", e);
  if (outcome.exit_code != 0) {
    if (outcome.exit_code == 2) fmt::print(stderr, "nothing merged\n");
    fmt::print(stderr, "{}", campaign::slurm_rerun_advice(out, outcome.failed_shards));
    return outcome.exit_code;
  }
  fmt::print("{} shards: {} runs, {} completed, {} unsafe\n{}\n{}\n", outcome.shard_count, outcome.runs,
             outcome.completed, outcome.unsafe, outcome.json_path, outcome.markdown_path);
  return 0;
}

int status(const std::string& dir) {
  const auto report = campaign::campaign_status(dir);
  if (report.exit_code != 0) {
    fmt::print(stderr, "{}\n", report.error);
    return report.exit_code;
  }
  fmt::print("{}", report.text);
  return 0;
}

// Two campaign.json files (or the folders holding them) compared apart from where and when
// they ran; also their campaign.md apart from its "Ran ..." line. Exit 0 equal, 1 not, 2 unreadable.
std::string markdown_without_execution(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("Ran ", 0) != 0) out += line + "\n";
  }
  return out;
}

int diff(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  const auto file_of = [](const std::string& p) { return fs::is_directory(p) ? (fs::path(p) / "campaign.json") : fs::path(p); };
  const auto first = campaign::read_json_file(file_of(a).string());
  const auto second = campaign::read_json_file(file_of(b).string());
  for (const auto* read : {&first, &second}) {
    if (!read->json) {
      fmt::print(stderr, "{}\n", read->error);
      return 2;
    }
  }
  const auto patch = nlohmann::json::diff(campaign::without_execution(*first.json), campaign::without_execution(*second.json));
  constexpr std::size_t kShown = 20;
  for (std::size_t i = 0; i < patch.size() && i < kShown; ++i) {
    fmt::print("differs: {} ({})\n", patch[i]["path"].get<std::string>(), patch[i]["op"].get<std::string>());
  }
  if (patch.size() > kShown) fmt::print("... {} differences in all\n", patch.size());
  const fs::path md_a = file_of(a).parent_path() / "campaign.md";
  const fs::path md_b = file_of(b).parent_path() / "campaign.md";
  const bool md_differs =
      fs::exists(md_a) && fs::exists(md_b) && markdown_without_execution(md_a) != markdown_without_execution(md_b);
  if (md_differs) fmt::print("differs: {} and {} (apart from their Ran line)\n", md_a.string(), md_b.string());
  if (!patch.empty() || md_differs) return 1;
  fmt::print("{} and {}: the same campaign (apart from jobs, hosts, wall and solve times)\n", file_of(a).string(),
             file_of(b).string());
  return 0;
}

std::string this_executable() {
  std::error_code ec;
  const auto path = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("hitch") : path.string();
}

int slurm(campaign::SlurmOptions options, bool submit) {
  options.executable = this_executable();
  const auto scripts = campaign::write_slurm_scripts(options);
  for (const auto& e : scripts.errors) fmt::print(stderr, "{}\n", e);
  if (scripts.exit_code != 0) return scripts.exit_code;
  fmt::print("{}\n{}\n{}\n", scripts.shards_script, scripts.merge_script, scripts.submit_script);
  fmt::print("{} must be on a filesystem every node sees (each task checks the marker in slurm/)\n", options.out_dir);
  if (!submit) {
    fmt::print("submit with: bash {}\n", campaign::shell_quote(scripts.submit_script));
    return 0;
  }
  std::fflush(stdout);
  const int status = std::system(("bash " + campaign::shell_quote(scripts.submit_script)).c_str());
  if (status != 0) {
    fmt::print(stderr, "hitch campaign slurm: {} failed (is sbatch on PATH and the cluster up?)\n", scripts.submit_script);
    return 1;
  }
  return 0;
}

void add_run(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("run", "Run a campaign (or one shard of it) and write campaign.json and .md");
  auto args = std::make_shared<RunArguments>();
  cmd->add_option("--spec", args->spec, "Campaign spec (YAML)");
  cmd->add_option("--out", args->out, "Output folder (runs/NNNN/ per run)");
  cmd->add_option("--shard", args->shard, "Run only shard K/N: the runs k with k mod N = K; writes shard.json");
  cmd->add_option("--resume", args->resume, "Finish the interrupted campaign or shard in this folder");
  cmd->add_option("--jobs", args->jobs, "Runs at once (default: number of cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--run-time-limit-s", args->run_time_limit_s, "A run still going after this is killed")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([args] { hitch::cli::set_exit_code(run(*args)); });
}

void add_merge(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("merge", "Merge the shards of one campaign into campaign.json and .md");
  auto out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--out", *out, "Folder of the merged campaign")->required();
  cmd->add_option("shards", *shards, "Shard folders (each with its shard.json), all N of them")->required();
  cmd->callback([out, shards] { hitch::cli::set_exit_code(merge(*out, *shards)); });
}

void add_status(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("status", "Shards and runs done so far, unsafe and other counts");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "A campaign's, shard's or hitch campaign slurm's folder")->required();
  cmd->callback([dir] { hitch::cli::set_exit_code(status(*dir)); });
}

void add_diff(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("diff", "Compare two campaigns apart from where and when they ran");
  auto a = std::make_shared<std::string>();
  auto b = std::make_shared<std::string>();
  cmd->add_option("a", *a, "campaign.json or its folder")->required();
  cmd->add_option("b", *b, "campaign.json or its folder")->required();
  cmd->callback([a, b] { hitch::cli::set_exit_code(diff(*a, *b)); });
}

void add_slurm(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("slurm", "Write (and --submit) a Slurm job array of shards and its merge job");
  auto options = std::make_shared<campaign::SlurmOptions>();
  auto submit = std::make_shared<bool>(false);
  cmd->add_option("--spec", options->spec, "Campaign spec (YAML)")->required();
  cmd->add_option("--out", options->out_dir, "Campaign folder, on a filesystem every node sees")->required();
  cmd->add_option("--array", options->array, "Number of shard tasks N")->required();
  cmd->add_option("--cpus-per-task", options->cpus_per_task, "CPUs of each task, its runs at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--partition", options->partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--time", options->time, "Each task's time limit, as sbatch --time takes it");
  cmd->add_option("--run-time-limit-s", options->run_time_limit_s, "A run still going after this is killed")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--submit", *submit, "Submit the array and the merge with sbatch");
  cmd->callback([options, submit] { hitch::cli::set_exit_code(slurm(*options, *submit)); });
}

const bool registered = hitch::cli::register_command(
    "campaign", "Fault campaigns: many HIL runs drawn from a spec, in parallel, sharded or on Slurm",
    [](CLI::App& parent) {
      parent.require_subcommand(1);
      add_run(parent);
      add_merge(parent);
      add_status(parent);
      add_slurm(parent);
      add_diff(parent);
    });

}  // namespace
