#pragma once
// Reads a scenario's `faults:` list (already checked by the schema for key names, types, enums
// and ranges) into FaultSpecs, checking what the schema cannot say: a field that belongs to
// another kind, a field the kind requires, a component that the scenario's controller set does
// not have. Every error names file, line and key (faults[i].field).
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

// The 1-based line of a node in its file; 0 where yaml-cpp has no mark (an undefined node).
int line_of(const YAML::Node& node);

void read_faults(const YAML::Node& faults, const std::string& file, ControllerKind controller,
                 std::vector<FaultSpec>& out, std::vector<ScenarioError>& errors);

}  // namespace hitch::hil
