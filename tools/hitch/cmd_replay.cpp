// `hitch replay FILE`: re-runs a recorded vehicle graph (`hitch hil run --record FILE` or
// `hitch run --record FILE`) from its record log and says whether every output of every
// replayed component (the supervisor's actuator commands and modes among them) matched the
// record bit for bit: exit 0 if so, 1 with the first tick and port that differ, 2 for a record
// that cannot be read (truncated, corrupt, of another schema) or does not fit this build.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "app/hil_run/hil_replay.hpp"
#include "app/vehicle_graph/vehicle_replay.hpp"
#include "framework/runtime/record_log.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

int replay(const std::string& path) {
  std::string error;
  const auto log = hitch::rt::read_record_log(path, error);
  if (!log) {
    fmt::print(stderr, "hitch replay: {}\n", error);
    return 2;
  }
  YAML::Node metadata;
  try {
    metadata = YAML::Load(log->metadata);
  } catch (const YAML::Exception& e) {
    fmt::print(stderr, "hitch replay: {}: its metadata is not YAML: {}\n", path, e.what());
    return 2;
  }
  const std::string source = metadata.IsMap() && metadata["source"] ? metadata["source"].as<std::string>() : "";
  hitch::app::GraphReplay result;
  if (source == "hil") {
    result = hitch::app::replay_hil_record(*log, metadata);
  } else if (source == "vehicle") {
    result = hitch::vehicle_graph::replay_vehicle_record(*log, metadata);
  } else {
    fmt::print(stderr,
               "hitch replay: {}: a record of source '{}'; this build replays the records of HIL runs (source: hil) "
               "and of the vehicle graph (source: vehicle)\n",
               path, source);
    return 2;
  }
  if (!result.error.empty()) {
    fmt::print(stderr, "hitch replay: {}: {}\n", path, result.error);
    return 2;
  }
  // unresolved: steps released before the record ended whose results it never reached.
  fmt::print("{:<22} {:>8} {:>10} {:>10} {:>10}\n", "component", "steps", "outputs", "mismatches", "unresolved");
  for (const auto& c : result.components) {
    fmt::print("{:<22} {:>8} {:>10} {:>10} {:>10}\n", c.name, c.result.steps, c.result.compared_outputs,
               c.result.mismatches, c.result.unresolved_steps);
  }
  std::string skipped;
  for (const auto& name : result.not_replayed) skipped += (skipped.empty() ? "" : ", ") + name;
  fmt::print("not replayed (their inputs are devices or other processes): {}\n", skipped);
  if (const auto* first = result.first_mismatch()) {
    fmt::print("differs: {}\n", first->result.first_mismatch);
    return 1;
  }
  for (const auto& c : result.components) {
    if (!c.result.error.empty()) {
      fmt::print(stderr, "hitch replay: {}: {}\n", c.name, c.result.error);
      return 2;
    }
  }
  if (!result.identical()) {
    fmt::print(stderr, "hitch replay: {}: nothing was replayed\n", path);
    return 2;
  }
  fmt::print("identical: every output of every replayed component matched the record bit for bit\n");
  return 0;
}

const bool registered = hitch::cli::register_command(
    "replay", "Re-run a recorded vehicle graph (hitch hil run or hitch run --record FILE) and compare every output with the record",
    [](CLI::App& sub) {
      auto path = std::make_shared<std::string>();
      sub.add_option("FILE", *path, "the record log")->required();
      sub.callback([path] { hitch::cli::set_exit_code(replay(*path)); });
    });

}  // namespace
