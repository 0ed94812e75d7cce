#include "tools/hitch/command_registry.hpp"

#include <map>

namespace hitch::cli {
namespace {

struct Registration {
  std::string description;
  CommandSetup setup;
};

// Function-local so registration from other translation units never sees it unconstructed.
std::map<std::string, Registration>& registry() {
  static std::map<std::string, Registration> commands;
  return commands;
}

int g_exit_code = 0;

}  // namespace

bool register_command(std::string name, std::string description, CommandSetup setup) {
  registry().emplace(std::move(name), Registration{std::move(description), std::move(setup)});
  return true;
}

void add_registered_commands(CLI::App& app) {
  for (auto& [name, registration] : registry()) {
    CLI::App* sub = app.add_subcommand(name, registration.description);
    registration.setup(*sub);
  }
}

void set_exit_code(int code) { g_exit_code = code; }
int exit_code() { return g_exit_code; }

}  // namespace hitch::cli
