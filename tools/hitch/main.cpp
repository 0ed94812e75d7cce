#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "app/hil_run/hil_vehicle.hpp"
#include "tools/hitch/command_registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hitch: real-time control stack for an autonomous tractor-trailer"};
  app.set_version_flag("--version", "hitch 0.1.0");
  app.require_subcommand(1);
  // The vehicle graph is the vehicle of every HIL run (hil run, demo, campaign run).
  hitch::app::install_hil_vehicle();
  hitch::cli::add_registered_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hitch: %s\n", e.what());
    return 1;
  }
  return hitch::cli::exit_code();
}
