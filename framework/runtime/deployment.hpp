#pragma once
// A deployment file, parsed and checked against schemas/deployment.schema.json and against
// the rules a schema cannot express (names unique, references resolve, offsets < divisors).
// Errors read "file:line: key: message".
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framework/config/schema_validator.hpp"
#include "framework/runtime/realtime.hpp"

namespace hitch::rt {

enum class ClockKind { simulated, monotonic };

struct RateGroupSpec {
  std::string name;
  std::uint32_t divisor = 1;
  std::uint32_t offset = 0;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  std::string rate_group;
  std::int64_t budget_ns = 0;
  bool worker = false;
  bool events = false;
  bool publish_on_completion = false;  // a worker's result when done within budget, not at its deadline
  std::uint32_t overrun_limit = 6;
  YAML::Node parameters;
  int line = 0;
};

struct ConnectionSpec {
  std::string from_component, from_port, to_component, to_port;
  std::int64_t max_age_ns = 0;  // 0: no staleness check
  bool delayed = false;
  int line = 0;
};

struct Deployment {
  std::string file;
  double base_rate_hz = 0;
  std::int64_t base_period_ns = 0;
  ClockKind clock = ClockKind::simulated;
  std::uint64_t seed = 0;
  double lockstep_wait_limit_s = 10;
  std::uint32_t event_capacity = 1024;
  RealtimeSettings realtime;
  std::vector<RateGroupSpec> rate_groups;
  std::vector<ComponentSpec> components;
  std::vector<ConnectionSpec> connections;
  // Sections the runtime does not interpret, checked against the schema only: the vehicle's
  // I/O, the DDS bindings and the mission (app/vehicle_graph parses them). Undefined
  // when absent.
  YAML::Node io;
  YAML::Node dds;
  YAML::Node mission;

  const RateGroupSpec* find_group(const std::string& name) const;
  const ComponentSpec* find_component(const std::string& name) const;
};

struct DeploymentResult {
  std::optional<Deployment> deployment;
  std::vector<config::ValidationError> errors;
};

// The schema text as built in from schemas/deployment.schema.json.
const char* deployment_schema_json();

DeploymentResult load_deployment(const std::string& path);
DeploymentResult parse_deployment(const std::string& yaml_text, const std::string& file_name);

}  // namespace hitch::rt
