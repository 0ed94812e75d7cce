#pragma once
// `hitch replay` of a HIL run's record (`hitch hil run --record FILE`): the record's metadata
// holds the scenario and the vehicle's deployment, from which the vehicle's configuration is
// rebuilt as the run built it; then every port-driven component is replayed (graph_replay.hpp).
#include <yaml-cpp/yaml.h>

#include "app/vehicle_components/graph_replay.hpp"

namespace hitch::app {

GraphReplay replay_hil_record(const rt::RecordedLog& log, const YAML::Node& metadata);

}  // namespace hitch::app
