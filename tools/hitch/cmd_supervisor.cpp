// `hitch supervisor --config FILE`: the supervisor in its own process. It watches the
// controller process over DDS (liveliness, deadline) and stops the vehicle itself over its
// own CAN access when the controller dies or goes silent (components/operator).
#include <fmt/core.h>

#include <atomic>
#include <csignal>
#include <memory>
#include <string>

#include "components/operator/supervisor_process.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

std::atomic<bool> g_supervisor_stop{false};
void on_stop_signal(int) { g_supervisor_stop.store(true); }

struct SupervisorOptions {
  std::string config;
  double run_for_s = 0;
};

const bool registered = hitch::cli::register_command(
    "supervisor", "Run the supervisor process: watch the controller over DDS, stop the vehicle over CAN if it is lost",
    [](CLI::App& sub) {
      auto options = std::make_shared<SupervisorOptions>();
      sub.add_option("--config", options->config, "deployment file with dds and supervisor sections")->required();
      sub.add_option("--run-for-s", options->run_for_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
          ->check(CLI::NonNegativeNumber);
      sub.callback([options] {
        std::string error;
        const auto config = hitch::operator_io::load_supervisor_config(options->config, error);
        if (!config) {
          fmt::print(stderr, "hitch supervisor: {}\n", error);
          hitch::cli::set_exit_code(2);
          return;
        }
        std::signal(SIGINT, on_stop_signal);
        std::signal(SIGTERM, on_stop_signal);
        hitch::cli::set_exit_code(hitch::operator_io::run_supervisor_process(*config, g_supervisor_stop, options->run_for_s));
      });
    });

}  // namespace
