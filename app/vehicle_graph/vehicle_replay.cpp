#include "app/vehicle_graph/vehicle_replay.hpp"

#include "app/vehicle_components/vehicle_components.hpp"
#include "app/vehicle_graph/graph_deployment.hpp"
#include "app/vehicle_graph/graph_vehicle.hpp"
#include "app/vehicle_graph/telemetry_components.hpp"
#include "contracts/path/path.hpp"

namespace hitch::vehicle_graph {

std::string vehicle_record_metadata(const std::string& deployment_file, const std::string& io_base,
                                    const std::string& deployment_text) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "source" << YAML::Value << "vehicle";
  e << YAML::Key << "deployment_file" << YAML::Value << deployment_file;
  e << YAML::Key << "io_base" << YAML::Value << io_base;
  e << YAML::Key << "deployment" << YAML::Value << YAML::Literal << deployment_text;
  e << YAML::EndMap;
  return e.c_str();
}

app::GraphReplay replay_vehicle_record(const rt::RecordedLog& log, const YAML::Node& metadata) {
  app::GraphReplay out;
  if (!metadata["deployment"]) {
    out.error = "the record's metadata lacks the deployment";
    return out;
  }
  const std::string file =
      metadata["deployment_file"] ? metadata["deployment_file"].as<std::string>() : std::string("deployment");
  const std::string io_base = metadata["io_base"] ? metadata["io_base"].as<std::string>() : std::string();
  const GraphDeploymentLoad loaded = parse_graph_deployment(metadata["deployment"].as<std::string>(), file, io_base);
  if (!loaded.ok()) {
    out.error = "the record's deployment: " +
                (loaded.errors.empty() ? std::string("unreadable") : loaded.errors.front().to_string());
    return out;
  }
  const GraphDeployment& deployment = *loaded.deployment;
  std::string error;
  const auto path = reference::Path::create(deployment.mission.start, deployment.mission.segments, error);
  if (!path) {
    out.error = "the record's deployment: mission.path: " + error;
    return out;
  }
  vehicle_ports::VehicleSetup setup;
  vehicle_setup_for(deployment, *path, setup);
  // The drivers are not replayed, so they get no devices; the telemetry components publish
  // nothing themselves (the DDS components do), so they need no bridge.
  const app::VehicleDevices devices{};
  TelemetryContext telemetry;
  rt::ComponentRegistry registry;
  app::register_vehicle_components(registry, setup, devices);
  register_telemetry_components(registry, setup, telemetry);
  return app::replay_graph(log, deployment.runtime, registry);
}

}  // namespace hitch::vehicle_graph
