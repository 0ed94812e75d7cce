// `hitch supervisor --config FILE`: the supervisor in its own process. It watches the
// controller process over DDS (liveliness, deadline) and stops the vehicle itself over its
// own CAN access when the controller dies or goes silent (components/operator).
#include <fmt/core.h>

#include <memory>
#include <string>

#include "supervisor/standby/supervisor_process.hpp"
#include "tools/hitch/command_registry.hpp"
#include "tools/hitch/stop_signals.hpp"

namespace {

struct SupervisorOptions {
  std::string config;
  std::string io_base;
  double run_for_s = 0;
};

// As `hitch run --io-base`: a relative userspace CAN socket is the HIL's, in its out directory.
std::string resolve_against(const std::string& base, const std::string& path) {
  if (base.empty() || path.empty() || path.front() == '/') return path;
  return base.back() == '/' ? base + path : base + "/" + path;
}

const bool registered = hitch::cli::register_command(
    "supervisor", "Run the supervisor process: watch the controller over DDS, stop the vehicle over CAN if it is lost",
    [](CLI::App& sub) {
      auto options = std::make_shared<SupervisorOptions>();
      sub.add_option("--config", options->config, "deployment file with dds and supervisor sections")->required();
      sub.add_option("--io-base", options->io_base,
                     "directory a relative supervisor.can.socket is resolved against (the HIL's out directory)");
      sub.add_option("--run-for-s", options->run_for_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
          ->check(CLI::NonNegativeNumber);
      sub.callback([options] {
        std::string error;
        auto config = hitch::operator_io::load_supervisor_config(options->config, error);
        if (!config) {
          fmt::print(stderr, "hitch supervisor: {}\n", error);
          hitch::cli::set_exit_code(2);
          return;
        }
        if (config->can.kind == hitch::operator_io::CanAccess::Kind::userspace) {
          config->can.socket_path = resolve_against(options->io_base, config->can.socket_path);
        }
        hitch::cli::install_stop_signals();
        const int code = hitch::operator_io::run_supervisor_process(*config, hitch::cli::stop_requested(), options->run_for_s);
        hitch::cli::set_exit_code(hitch::cli::exit_code_after_signals(code));
      });
    });

}  // namespace
