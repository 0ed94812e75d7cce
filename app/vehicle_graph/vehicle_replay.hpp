#pragma once
// `hitch replay` of a vehicle graph's record (`hitch run --record FILE`): the record's metadata
// holds the graph deployment file as the run read it, from which the mission and the
// components' configuration are rebuilt as the run built them; then every port-driven
// component is replayed (app/vehicle_components/graph_replay.hpp). The DDS, operator and
// driver components are not: their recorded outputs are what the others receive.
#include <string>

#include <yaml-cpp/yaml.h>

#include "app/vehicle_components/graph_replay.hpp"

namespace hitch::vehicle_graph {

// The metadata `hitch run --record` writes: source "vehicle", the deployment file's name, the
// --io-base it was resolved against, and its text.
std::string vehicle_record_metadata(const std::string& deployment_file, const std::string& io_base,
                                    const std::string& deployment_text);

app::GraphReplay replay_vehicle_record(const rt::RecordedLog& log, const YAML::Node& metadata);

}  // namespace hitch::vehicle_graph
