// `hitch monitor`: a live terminal view of a running system over DDS (mode, tracking error,
// solver times, faults, GPS status, component health, last events). `--once --json` prints
// one snapshot as JSON and exits: 0 when anything was received, 1 when nothing was.
#include <fmt/core.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "app/operator/monitor_snapshot.hpp"
#include "tools/hitch/command_registry.hpp"
#include "tools/hitch/stop_signals.hpp"

namespace {

struct MonitorOptions {
  std::string config = "framework/dds/hitch-dds.yaml";
  bool once = false;
  bool json = false;
  double period_s = 0.5;
  double wait_s = 3;
};

int run_monitor(const MonitorOptions& options) {
  std::string error;
  const auto settings = hitch::dds::load_dds_settings(options.config, error);
  hitch::operator_io::MonitorView view;
  if (!settings || !view.open(*settings, error)) {
    fmt::print(stderr, "hitch monitor: {}\n", error);
    return 2;
  }
  const auto period = std::chrono::duration<double>(options.period_s);
  if (options.once) {
    // Wait for the supervisor's status (it publishes periodically), then one more period
    // so the other topics' newest samples are in too.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.wait_s);
    while (!view.has_status() && std::chrono::steady_clock::now() < give_up) {
      view.poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(period);
    view.poll();
    if (options.json) {
      fmt::print("{}\n", view.snapshot().dump());
    } else {
      fmt::print("{}", view.render_text(false));
    }
    if (!view.has_any()) fmt::print(stderr, "hitch monitor: nothing received within {} s\n", options.wait_s);
    return view.has_any() ? 0 : 1;
  }
  hitch::cli::install_stop_signals();
  while (!hitch::cli::stop_requested().load()) {
    view.poll();
    if (options.json) {
      fmt::print("{}\n", view.snapshot().dump());
    } else {
      fmt::print("{}", view.render_text(true));
    }
    std::fflush(stdout);
    // In slices, so a signal ends the view within 50 ms whatever the refresh period.
    const auto next = std::chrono::steady_clock::now() + period;
    while (!hitch::cli::stop_requested().load() && std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  std::fflush(stdout);
  return hitch::cli::exit_code_after_signals(0);
}

const bool registered = hitch::cli::register_command(
    "monitor", "Live view of a running system over DDS (--once --json: one JSON snapshot)", [](CLI::App& sub) {
      auto options = std::make_shared<MonitorOptions>();
      sub.add_option("--config", options->config, "deployment file with the dds section")->capture_default_str();
      sub.add_flag("--once", options->once, "print one snapshot and exit");
      sub.add_flag("--json", options->json, "JSON instead of the terminal page");
      sub.add_option("--period-s", options->period_s, "refresh period")->check(CLI::Range(0.05, 60.0))->capture_default_str();
      sub.add_option("--wait-s", options->wait_s, "with --once: wait this long for the supervisor's status")
          ->check(CLI::Range(0.0, 60.0))->capture_default_str();
      sub.callback([options] { hitch::cli::set_exit_code(run_monitor(*options)); });
    });

}  // namespace
