#pragma once
// Reads a SupervisorConfig from YAML, validated against schemas/supervisor.schema.json by
// framework/config's validator: every error reads "file:line: key: message". Absent keys keep
// the defaults of supervisor_config.hpp (the schema documents the same defaults).
#include <yaml-cpp/yaml.h>

#include <string>

#include "supervisor/supervisor_config.hpp"

namespace hitch::supervisor {

// The schema text (embedded at build time from schemas/supervisor.schema.json).
const char* supervisor_schema_json() noexcept;

bool load_supervisor_config_file(const std::string& path, SupervisorConfig& config, std::string& error);
bool load_supervisor_config_string(const std::string& yaml, const std::string& file_name,
                                   SupervisorConfig& config, std::string& error);
// A node inside another document (a scenario's `supervisor:` block): file names the document.
bool load_supervisor_config_node(YAML::Node node, const std::string& file, SupervisorConfig& config,
                                 std::string& error);

}  // namespace hitch::supervisor
