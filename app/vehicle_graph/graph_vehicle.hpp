#pragma once
// What the vehicle graph's components are built with when `hitch run` drives a vehicle (or a
// real-time HIL) from a deployment file: the mission's path, the supervisor's and the stack's
// configuration (vehicle_ports::VehicleSetup), and the devices the drivers open (the receivers'
// serial lines and datum, the CAN database and transport). Built before the runtime, outlives
// it; nothing in it changes after create().
#include <memory>
#include <string>

#include "app/vehicle_components/vehicle_components.hpp"
#include "app/vehicle_graph/graph_deployment.hpp"
#include "contracts/dbc/can_database.hpp"
#include "contracts/path/path.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/can/can_transport.hpp"
#include "framework/can/recovering_can_transport.hpp"

namespace hitch::vehicle_graph {

// The components' configuration for a deployment's mission on `path` (which must outlive
// `setup`): what create() builds and what a replay of the graph's record rebuilds.
void vehicle_setup_for(const GraphDeployment& deployment, const reference::Path& path,
                       vehicle_ports::VehicleSetup& setup);

class GraphVehicle {
 public:
  // transport: null opens the deployment's CAN backend (io.can); a test passes a HIL's endpoint.
  // Null with error set on failure.
  static std::unique_ptr<GraphVehicle> create(const GraphDeployment& deployment, const std::string& dbc_path,
                                              can::CanTransport* transport, std::string& error);

  const vehicle_ports::VehicleSetup& setup() const noexcept { return setup_; }
  const app::VehicleDevices& devices() const noexcept { return devices_; }
  const reference::Path& path() const noexcept { return path_; }
  const GraphDeployment& deployment() const noexcept { return deployment_; }
  // The runtime built from these devices: controller_restarter applies the supervisor's
  // restarts on it. Call after Runtime::build, before the graph runs.
  void attach(rt::Runtime& runtime) noexcept { lifecycle_.runtime.store(&runtime, std::memory_order_release); }

 private:
  GraphVehicle(const GraphDeployment& deployment, reference::Path path);

  GraphDeployment deployment_;
  reference::Path path_;
  can_bus::CanDatabase database_;
  std::unique_ptr<can::CanTransport> owned_transport_;
  std::unique_ptr<can::RecoveringCanTransport> driver_;  // bus-off recovery over the backend
  vehicle_ports::VehicleSetup setup_;
  app::VehicleDevices devices_;
  app::RuntimeLifecycle lifecycle_;
};

}  // namespace hitch::vehicle_graph
