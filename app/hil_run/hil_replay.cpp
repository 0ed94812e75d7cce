#include "app/hil_run/hil_replay.hpp"

#include "app/hil_run/hil_vehicle.hpp"
#include "app/vehicle_components/vehicle_components.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::app {

GraphReplay replay_hil_record(const rt::RecordedLog& log, const YAML::Node& metadata) {
  GraphReplay out;
  if (!metadata["scenario"] || !metadata["deployment"] || !metadata["speed_at_full_valve_mps"]) {
    out.error = "the record's metadata lacks the scenario, the deployment or the full-valve speed";
    return out;
  }
  const std::string file = metadata["scenario_file"] ? metadata["scenario_file"].as<std::string>() : "scenario";
  const hil::ScenarioLoad loaded = hil::load_scenario_text(metadata["scenario"].as<std::string>(), file);
  if (!loaded.ok()) {
    out.error = "the record's scenario: " + (loaded.errors.empty() ? std::string("unreadable") : loaded.errors.front().to_string());
    return out;
  }
  const hil::Scenario& scenario = *loaded.scenario;
  std::string error;
  const auto path = reference::Path::create(scenario.path_start, scenario.segments, error);
  if (!path) {
    out.error = "the record's scenario: path: " + error;
    return out;
  }
  vehicle_ports::VehicleSetup setup;
  if (!vehicle_setup_for(scenario, *path, metadata["speed_at_full_valve_mps"].as<double>(), setup, error)) {
    out.error = "the record's scenario: " + error;
    return out;
  }
  const rt::DeploymentResult deployment = rt::parse_deployment(metadata["deployment"].as<std::string>(), file + " (deployment)");
  if (!deployment.deployment) {
    out.error = "the record's deployment: " + (deployment.errors.empty() ? std::string("unreadable") : deployment.errors.front().to_string());
    return out;
  }
  // The drivers are not replayed, so they get no devices.
  const VehicleDevices devices{};
  rt::ComponentRegistry registry;
  register_vehicle_components(registry, setup, devices);
  return replay_graph(log, *deployment.deployment, registry);
}

}  // namespace hitch::app
