// `hitch version`: what was built and how, for bug reports and bench logs.
#include <fmt/core.h>

#include "tools/hitch/command_registry.hpp"

namespace {

#ifdef NDEBUG
constexpr const char* kBuildKind = "optimised";
#else
constexpr const char* kBuildKind = "debug";
#endif

const bool registered = hitch::cli::register_command(
    "version", "Print hitch's version and build configuration", [](CLI::App& sub) {
      sub.callback([] { fmt::print("hitch 0.1.0 ({} build, {} {})\n", kBuildKind, __VERSION__, __DATE__); });
    });

}  // namespace
