// `hitch campaign run --spec FILE --out DIR [--jobs N]` (specs/hil-interface.md, Campaigns):
// many HIL runs drawn from a spec, each a child process of this binary. Exit 0 when the
// campaign ran (unsafe or incomplete runs are data), 2 with file:line: key: message for an
// invalid spec or base scenario, 1 when hitch itself failed. Logic: hil/campaign/.
#include <fmt/core.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <thread>

#include "hil/campaign/campaign.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

struct CampaignArguments {
  std::string spec;
  std::string out;
  int jobs = 0;
  double run_time_limit_s = 600.0;
};

// One line redrawn in place on a terminal; a line per finished run otherwise (logs, CI).
void print_progress(const hitch::hil::campaign::Progress& p, bool terminal) {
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

int run(const CampaignArguments& args) {
  hitch::hil::campaign::CampaignOptions options;
  options.out_dir = args.out;
  const unsigned cores = std::thread::hardware_concurrency();
  options.jobs = args.jobs > 0 ? args.jobs : static_cast<int>(cores > 0 ? cores : 1);
  options.run_time_limit_s = args.run_time_limit_s;
  const bool terminal = ::isatty(STDOUT_FILENO) == 1;
  const auto outcome = hitch::hil::campaign::run_campaign(
      args.spec, options, [terminal](const hitch::hil::campaign::Progress& p) { print_progress(p, terminal); });
  for (const auto& e : outcome.errors) fmt::print(stderr, "{}\n", e);
  if (outcome.exit_code != 0) return outcome.exit_code;
  fmt::print("{} runs, {} completed, {} unsafe\n{}\n{}\n", outcome.runs, outcome.completed, outcome.unsafe,
             outcome.json_path, outcome.markdown_path);
  return 0;
}

const bool registered = hitch::cli::register_command(
    "campaign", "Fault campaigns: many HIL runs drawn from a spec, in parallel", [](CLI::App& campaign) {
      campaign.require_subcommand(1);
      CLI::App* run_cmd = campaign.add_subcommand("run", "Run a campaign and write campaign.json and campaign.md");
      auto args = std::make_shared<CampaignArguments>();
      run_cmd->add_option("--spec", args->spec, "Campaign spec (YAML)")->required();
      run_cmd->add_option("--out", args->out, "Output folder (runs/NNNN/ per run)")->required();
      run_cmd->add_option("--jobs", args->jobs, "Runs at once (default: number of cores)")->check(CLI::NonNegativeNumber);
      run_cmd->add_option("--run-time-limit-s", args->run_time_limit_s, "A run still going after this is killed")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      run_cmd->callback([args] { hitch::cli::set_exit_code(run(*args)); });
    });

}  // namespace
