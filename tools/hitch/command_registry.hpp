#pragma once
// Subcommands register themselves at static-initialisation time; main() builds the CLI11
// app from the registry. A registration names the subcommand and a function that adds its
// options and its callback to the CLI11 subcommand it is given.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace hitch::cli {

using CommandSetup = std::function<void(CLI::App& subcommand)>;

// Returns true so it can initialise a namespace-scope constant in the command's file.
bool register_command(std::string name, std::string description, CommandSetup setup);

// Adds every registered subcommand to app, in name order.
void add_registered_commands(CLI::App& app);

// Exit code a subcommand's callback asks for; main() returns it.
void set_exit_code(int code);
int exit_code();

}  // namespace hitch::cli
