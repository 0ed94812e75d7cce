#include "app/vehicle_components/graph_replay.hpp"

#include <map>
#include <set>

namespace hitch::app {

bool GraphReplay::identical() const {
  if (!error.empty() || components.empty()) return false;
  for (const auto& c : components) {
    if (!c.result.identical()) return false;
  }
  return true;
}

const ComponentReplay* GraphReplay::first_mismatch() const {
  const ComponentReplay* first = nullptr;
  for (const auto& c : components) {
    if (c.result.mismatches == 0) continue;
    if (first == nullptr || c.result.first_mismatch_tick < first->result.first_mismatch_tick) first = &c;
  }
  return first;
}

bool is_io_component_type(const std::string& type) {
  static const std::set<std::string> devices_and_processes = {"gps_receiver", "can_sensor_input", "actuator_output",
                                                              "operator_commands", "graph_events"};
  return devices_and_processes.count(type) > 0 || type.rfind("dds_", 0) == 0;
}

GraphReplay replay_graph(const rt::RecordedLog& log, const rt::Deployment& deployment,
                         const rt::ComponentRegistry& registry) {
  GraphReplay out;
  // The recorded graph's component names by index, from the port table (every component has
  // at least its health output).
  std::map<std::uint16_t, std::string> names_by_index;
  for (const auto& port : log.ports) {
    const auto dot = port.name.find('.');
    if (dot != std::string::npos) names_by_index.emplace(port.component, port.name.substr(0, dot));
  }
  std::vector<std::string> names;
  for (const auto& [index, name] : names_by_index) {
    if (index != names.size()) {
      out.error = "the record's port table skips component " + std::to_string(names.size());
      return out;
    }
    names.push_back(name);
  }
  if (names.size() != deployment.components.size()) {
    out.error = "the record has " + std::to_string(names.size()) + " components, its deployment " +
                std::to_string(deployment.components.size());
    return out;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != deployment.components[i].name) {
      out.error = "the record's component " + std::to_string(i) + " is " + names[i] + ", its deployment's " +
                  deployment.components[i].name;
      return out;
    }
  }
  for (const rt::ComponentSpec& spec : deployment.components) {
    if (is_io_component_type(spec.type)) {
      out.not_replayed.push_back(spec.name);
      continue;
    }
    auto component = registry.create(spec.type);
    if (!component) {
      out.error = "component " + spec.name + ": no type " + spec.type + " in this build";
      return out;
    }
    component->set_name(spec.name);
    if (component->configure(spec.parameters, deployment.seed) != rt::ReturnCode::ok) {
      out.error = "component " + spec.name + ": its configuration is refused";
      return out;
    }
    component->on_graph_names(names);
    if (component->activate() != rt::ReturnCode::ok) {
      out.error = "component " + spec.name + ": it refused to start";
      return out;
    }
    ComponentReplay replay{spec.name, spec.type, rt::replay_component(log, spec.name, *component)};
    component->deactivate();
    out.components.push_back(std::move(replay));
  }
  return out;
}

}  // namespace hitch::app
