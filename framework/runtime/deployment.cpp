#include "framework/runtime/deployment.hpp"

#include <cmath>
#include <set>

#include "framework/runtime/deployment_schema.hpp"

namespace hitch::rt {
namespace {

int line_of(const YAML::Node& node) { return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

std::int64_t ms_to_ns(double ms) { return static_cast<std::int64_t>(std::llround(ms * 1e6)); }

bool split_endpoint(const std::string& text, std::string& component, std::string& port) {
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size() || text.find('.', dot + 1) != std::string::npos) {
    return false;
  }
  component = text.substr(0, dot);
  port = text.substr(dot + 1);
  return true;
}

DeploymentResult build(const config::LoadedDocument& loaded, const std::string& file) {
  DeploymentResult result;
  if (!loaded.ok()) {
    result.errors = loaded.errors;
    return result;
  }
  const YAML::Node& doc = loaded.document;
  auto error = [&](const YAML::Node& node, const std::string& key, const std::string& message) {
    result.errors.push_back({file, line_of(node), key, message});
  };
  Deployment d;
  d.file = file;
  d.base_rate_hz = doc["base_rate_hz"].as<double>();
  d.base_period_ns = static_cast<std::int64_t>(std::llround(1e9 / d.base_rate_hz));
  d.clock = doc["clock"].as<std::string>() == "monotonic" ? ClockKind::monotonic : ClockKind::simulated;
  d.seed = doc["seed"].as<std::uint64_t>();
  d.lockstep_wait_limit_s = doc["lockstep_wait_limit_s"].as<double>();
  d.event_capacity = doc["event_capacity"].as<std::uint32_t>();
  if (const YAML::Node rt = doc["realtime"]; rt.IsDefined()) {
    d.realtime.fifo_priority = rt["fifo_priority"].as<int>();
    d.realtime.cpu = rt["cpu"].as<int>();
    d.realtime.lock_memory = rt["lock_memory"].as<bool>();
  }

  auto section = [&doc](const char* key) {
    return doc[key].IsDefined() ? doc[key] : YAML::Node(YAML::NodeType::Undefined);
  };
  d.io = section("io");
  d.dds = section("dds");
  d.mission = section("mission");

  const YAML::Node groups = doc["rate_groups"];
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const YAML::Node g = groups[i];
    const std::string key = "rate_groups[" + std::to_string(i) + "]";
    RateGroupSpec spec{g["name"].as<std::string>(), g["divisor"].as<std::uint32_t>(), g["offset"].as<std::uint32_t>()};
    if (spec.offset >= spec.divisor) error(g["offset"], key + ".offset", "must be < divisor (" + std::to_string(spec.divisor) + ")");
    if (d.find_group(spec.name) != nullptr) error(g["name"], key + ".name", "duplicate rate group '" + spec.name + "'");
    d.rate_groups.push_back(spec);
  }

  const YAML::Node components = doc["components"];
  for (std::size_t i = 0; i < components.size(); ++i) {
    const YAML::Node c = components[i];
    const std::string key = "components[" + std::to_string(i) + "]";
    ComponentSpec spec;
    spec.name = c["name"].as<std::string>();
    spec.type = c["type"].as<std::string>();
    spec.rate_group = c["rate_group"].as<std::string>();
    spec.budget_ns = ms_to_ns(c["budget_ms"].as<double>());
    spec.worker = c["worker"].as<bool>();
    spec.events = c["events"].as<bool>();
    spec.publish_on_completion = c["publish"] && c["publish"].as<std::string>() == "on_completion";
    spec.overrun_limit = c["overrun_limit"].as<std::uint32_t>();
    // A valid node even when absent: yaml-cpp throws on type queries of a missing key.
    spec.parameters = c["parameters"].IsDefined() ? c["parameters"] : YAML::Node(YAML::NodeType::Undefined);
    spec.line = line_of(c);
    if (spec.name.empty() || spec.name.find('.') != std::string::npos) {
      error(c["name"], key + ".name", "must be non-empty and contain no '.'");
    }
    if (d.find_component(spec.name) != nullptr) error(c["name"], key + ".name", "duplicate component '" + spec.name + "'");
    const RateGroupSpec* group = d.find_group(spec.rate_group);
    if (group == nullptr) {
      error(c["rate_group"], key + ".rate_group", "no rate group named '" + spec.rate_group + "'");
    } else if (spec.worker) {
      const std::int64_t period_ns = d.base_period_ns * group->divisor;
      // The deadline falls on a base tick within the period, so a healthy worker's result is
      // in before its next release and the watchdog can judge it at that release.
      if (spec.budget_ns < d.base_period_ns || spec.budget_ns > period_ns) {
        error(c["budget_ms"], key + ".budget_ms",
              "a worker's budget must lie between one base tick and its rate group's period (" +
                  std::to_string(static_cast<double>(d.base_period_ns) * 1e-6) + " .. " +
                  std::to_string(static_cast<double>(period_ns) * 1e-6) + " ms)");
      }
    }
    d.components.push_back(spec);
  }

  const YAML::Node connections = doc["connections"];
  std::set<std::string> connected_inputs;
  for (std::size_t i = 0; i < connections.size(); ++i) {
    const YAML::Node c = connections[i];
    const std::string key = "connections[" + std::to_string(i) + "]";
    ConnectionSpec spec;
    spec.line = line_of(c);
    spec.delayed = c["delayed"].as<bool>();
    if (c["max_age_ms"].IsDefined()) spec.max_age_ns = ms_to_ns(c["max_age_ms"].as<double>());
    if (!split_endpoint(c["from"].as<std::string>(), spec.from_component, spec.from_port)) {
      error(c["from"], key + ".from", "expected 'component.port', got '" + c["from"].as<std::string>() + "'");
    } else if (d.find_component(spec.from_component) == nullptr) {
      error(c["from"], key + ".from", "no component named '" + spec.from_component + "'");
    }
    const std::string to = c["to"].as<std::string>();
    if (!split_endpoint(to, spec.to_component, spec.to_port)) {
      error(c["to"], key + ".to", "expected 'component.port', got '" + to + "'");
    } else if (d.find_component(spec.to_component) == nullptr) {
      error(c["to"], key + ".to", "no component named '" + spec.to_component + "'");
    } else if (!connected_inputs.insert(to).second) {
      error(c["to"], key + ".to", "input '" + to + "' already has a writer");
    }
    d.connections.push_back(spec);
  }
  if (result.errors.empty()) result.deployment = std::move(d);
  return result;
}

}  // namespace

const char* deployment_schema_json() { return kDeploymentSchemaJson; }

const RateGroupSpec* Deployment::find_group(const std::string& name) const {
  for (const auto& g : rate_groups) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

const ComponentSpec* Deployment::find_component(const std::string& name) const {
  for (const auto& c : components) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

DeploymentResult load_deployment(const std::string& path) {
  const config::SchemaValidator validator(YAML::Load(kDeploymentSchemaJson));
  return build(config::load_and_validate(path, validator), path);
}

DeploymentResult parse_deployment(const std::string& yaml_text, const std::string& file_name) {
  const config::SchemaValidator validator(YAML::Load(kDeploymentSchemaJson));
  return build(config::load_and_validate_string(yaml_text, file_name, validator), file_name);
}

}  // namespace hitch::rt
