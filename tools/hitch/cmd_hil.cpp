// `hitch hil run --scenario FILE --out DIR [--seed N] [--realtime [--vehicle external]] [--no-plots]
// [--keep-logs all|failed|none]` (docs/hil-interface.md, docs/hil.md): one HIL run, then its PNG
// plots (hil/report) unless --no-plots, then the bulky logs removed as --keep-logs says (default
// all; a campaign passes its spec's keep_logs, default failed). With --vehicle external the HIL
// runs alone on the wall clock and prints `hil ready: OUT` once OUT/can.sock, OUT/gps-tractor and
// OUT/gps-trailer exist; they are removed when the run ends. It reads the vehicle's supervisor
// modes from DDS (--dds-config, default framework/dds/hitch-dds.yaml as hitch monitor's; without
// the default file it says so and records none).
// Exit 0 when the run completed (an unsafe run is data, not an error), 2 with
// file:line: key: message for an invalid scenario, 1 when hitch itself failed (a plot that
// cannot be drawn included: the run's files are written before). SIGINT or SIGTERM stops the
// run before its next tick: it writes summary.json ("interrupted": true), trace.csv, events.jsonl
// and the logs so far, removes can.sock and the gps-* links, and exits 130 or 143.
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/dds/dds_settings.hpp"
#include "hil/report/plots.hpp"
#include "hil/run/hil_run.hpp"
#include "hil/run/live_faults.hpp"
#include "hil/scenario/scenario.hpp"
#include "tools/hitch/command_registry.hpp"
#include "tools/hitch/stop_signals.hpp"

namespace {

struct HilRunArguments {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  bool realtime = false;
  std::string vehicle = "internal";
  bool no_plots = false;
  std::string keep_logs = "all";
  std::string deployment;
  std::string record;
  std::string dds_config;
};

constexpr const char* kDefaultDdsConfig = "framework/dds/hitch-dds.yaml";

int run(const HilRunArguments& args) {
  const auto loaded = hitch::hil::load_scenario_file(args.scenario);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) fmt::print(stderr, "{}\n", e.to_string());
    return 2;
  }
  hitch::hil::RunOptions options;
  options.out_dir = args.out;
  options.seed = args.seed;
  options.realtime = args.realtime;
  options.deployment = args.deployment;
  options.record_path = args.record;
  options.external_vehicle = args.vehicle == "external";
  options.keep_logs = hitch::hil::keep_logs_from_string(args.keep_logs).value_or(hitch::hil::KeepLogs::kAll);
  if (options.external_vehicle && !options.realtime) {
    fmt::print(stderr, "hitch hil run: --vehicle external needs --realtime\n");
    return 2;
  }
  if (!args.dds_config.empty() && !options.external_vehicle) {
    fmt::print(stderr, "hitch hil run: --dds-config is for --vehicle external (an internal vehicle's modes are the HIL's own)\n");
    return 2;
  }
  if (options.external_vehicle) {
    const std::string file = args.dds_config.empty() ? kDefaultDdsConfig : args.dds_config;
    if (args.dds_config.empty() && !std::filesystem::exists(file)) {
      fmt::print(stderr, "hitch hil run: {} not found: the external vehicle's modes are not recorded (--dds-config FILE)\n", file);
    } else {
      std::string error;
      options.vehicle_dds = hitch::dds::load_dds_settings(file, error);
      if (!options.vehicle_dds) {
        fmt::print(stderr, "hitch hil run: {}\n", error);
        return 2;
      }
    }
  }
  if (options.realtime) {
    options.on_ready = [](const std::string& out) {
      fmt::print("hil ready: {}\n", out);
      std::fflush(stdout);
    };
  }
  if (!args.no_plots) {
    options.on_outputs_written = [](const std::string& out, std::string& error) {
      if (hitch::hil::write_run_plots(out, error)) return true;
      error = "plots: " + error;
      return false;
    };
  }
  hitch::cli::install_stop_signals();
  options.stop = &hitch::cli::stop_requested();
  const auto outcome = hitch::hil::run_scenario(*loaded.scenario, options);
  if (!outcome.completed && !outcome.interrupted) {
    fmt::print(stderr, "{}{}\n", outcome.vehicle_refused ? "" : "hitch hil run: ", outcome.error);
    return hitch::cli::exit_code_after_signals(outcome.vehicle_refused ? 2 : 1);
  }
  if (outcome.interrupted) fmt::print(stderr, "hitch hil run: interrupted by a signal; what it had is in {}\n", outcome.summary_path);
  fmt::print("{}\n", outcome.summary_path);
  std::fflush(stdout);
  return hitch::cli::exit_code_after_signals(0);
}

struct HilInjectArguments {
  std::string out;
  std::string kind;
  std::vector<std::string> fields;
  double timeout_s = 3.0;
};

const bool registered = hitch::cli::register_command(
    "hil", "Hardware-in-the-loop runs against the simulated tractor-trailer", [](CLI::App& hil) {
      hil.require_subcommand(1);
      CLI::App* run_cmd = hil.add_subcommand("run", "Run one scenario and write summary.json, trace.csv, events.jsonl");
      auto args = std::make_shared<HilRunArguments>();
      run_cmd->add_option("--scenario", args->scenario, "Scenario file (YAML)")->required();
      run_cmd->add_option("--out", args->out, "Output folder (created if needed)")->required();
      run_cmd->add_option("--seed", args->seed, "Overrides the scenario's seed");
      run_cmd->add_flag("--realtime", args->realtime, "Wall clock; CAN through a broker on OUT/can.sock");
      run_cmd->add_option("--deployment", args->deployment,
                          "The vehicle graph's deployment file (default: deployments/hil-lockstep.yaml, built in; "
                          "with --realtime deployments/hil-realtime-inprocess.yaml)");
      run_cmd->add_option("--vehicle", args->vehicle, "internal (the vehicle graph in this process) or external")
          ->check(CLI::IsMember({"internal", "external"}));
      run_cmd->add_option("--dds-config", args->dds_config,
                          "With --vehicle external: the deployment file whose dds section the vehicle's supervisor "
                          "modes are read with (monitor.events, monitor.status; default framework/dds/hitch-dds.yaml)");
      run_cmd->add_flag("--no-plots", args->no_plots, "Do not draw the PNG plots");
      run_cmd->add_option("--record", args->record,
                          "Write the vehicle graph's record log of every component input here (hitch replay FILE)");
      run_cmd->add_option("--keep-logs", args->keep_logs,
                          "Keep trace.csv, can.log, the .nmea files, path.csv and run.mcap: all (default), failed "
                          "(only for an unsafe run) or none; summary.json and events.jsonl always stay")
          ->check(CLI::IsMember({"all", "failed", "none"}));
      run_cmd->callback([args] { hitch::cli::set_exit_code(run(*args)); });
      // A fault into a running real-time HIL (hil/run/live_faults.hpp).
      CLI::App* inject_cmd = hil.add_subcommand("inject", "Inject a fault into a running hitch hil run --realtime");
      auto inject = std::make_shared<HilInjectArguments>();
      inject_cmd->add_option("--out", inject->out, "The running HIL's output folder")->required();
      inject_cmd->add_option("--timeout-s", inject->timeout_s, "How long to wait for the HIL to take it")
          ->check(CLI::Range(0.1, 60.0))
          ->capture_default_str();
      inject_cmd->add_option("kind", inject->kind, "A scenario fault kind (gps_dropout, can_loss, ...)")->required();
      inject_cmd->add_option("fields", inject->fields, "The fault's fields as key=value (duration_s=3 antenna=tractor)");
      inject_cmd->callback([inject] {
        const auto outcome = hitch::hil::inject_live_fault(inject->out, inject->kind, inject->fields, inject->timeout_s);
        fmt::print(outcome.exit_code == 0 ? stdout : stderr, "hitch hil inject: {}{}", outcome.message,
                   outcome.message.empty() || outcome.message.back() != '\n' ? "\n" : "");
        hitch::cli::set_exit_code(outcome.exit_code);
      });
    });

}  // namespace
