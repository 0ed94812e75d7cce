#pragma once
// `hitch hil run`, v1 (specs/hil-interface.md): the paper plant in lockstep with the control
// stack, one run from a scenario, writing summary.json, trace.csv and events.jsonl into a folder.
// Lockstep: the loop advances simulated time in 10 ms ticks; nothing in it reads a wall clock
// except the solver-time and wall_time_s measurements, which never reach trace.csv.
#include <optional>
#include <string>

#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

struct RunOptions {
  std::string out_dir;
  std::optional<std::uint64_t> seed;  // overrides the scenario's
  bool realtime = false;              // pace simulated time to the wall clock
};

struct RunOutcome {
  bool completed = false;      // the run reached its end (summary.json written)
  std::string error;           // why hitch could not run or write its outputs
  std::string summary_path;
};

RunOutcome run_scenario(const Scenario& scenario, const RunOptions& options);

}  // namespace hitch::hil
