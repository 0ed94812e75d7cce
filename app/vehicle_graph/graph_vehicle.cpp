#include "app/vehicle_graph/graph_vehicle.hpp"

#include "components/nmpc/horizon_schedule.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "components/vehicle_io/io_settings.hpp"

namespace hitch::vehicle_graph {

void vehicle_setup_for(const GraphDeployment& deployment, const reference::Path& path,
                       vehicle_ports::VehicleSetup& s) {
  const Mission& m = deployment.mission;
  s.path = &path;
  s.stack.controller = m.controller;
  s.stack.reference_mode = m.reference;
  s.stack.planned_speed_mps = m.speed_mps;
  s.stack.nmpc.intervals = nmpc::scheduled_intervals(m.speed_mps, s.stack.nmpc.interval_s);
  s.stack.lowlevel_sample_s = static_cast<double>(deployment.runtime.base_period_ns) * 1e-9;
  s.planned_speed_mps = m.speed_mps;
  s.supervisor = app::default_supervisor_config(contracts::tracking_mode(m.controller), m.speed_mps, m.corridor_m);
}

GraphVehicle::GraphVehicle(const GraphDeployment& deployment, reference::Path path)
    : deployment_(deployment), path_(std::move(path)) {}

std::unique_ptr<GraphVehicle> GraphVehicle::create(const GraphDeployment& deployment, const std::string& dbc_path,
                                                   can::CanTransport* transport, std::string& error) {
  auto path = reference::Path::create(deployment.mission.start, deployment.mission.segments, error);
  if (!path) {
    error = "mission.path: " + error;
    return nullptr;
  }
  std::unique_ptr<GraphVehicle> g(new GraphVehicle(deployment, std::move(*path)));
  if (!can_bus::load_dbc_file(dbc_path, g->database_, error)) {
    error = dbc_path + ": " + error;
    return nullptr;
  }
  if (transport == nullptr) {
    // The kernel filters on what the controller reads: the other nodes' messages.
    g->owned_transport_ = vehicle_io::open_can_transport(
        deployment.io.can, vehicle_io::ids_received_by(g->database_, deployment.io.can.node_name), error);
    if (!g->owned_transport_) return nullptr;
    transport = g->owned_transport_.get();
  }
  g->driver_ = std::make_unique<can::RecoveringCanTransport>(*transport, deployment.io.can.recovery);
  transport = g->driver_.get();
  vehicle_setup_for(deployment, g->path_, g->setup_);

  auto& d = g->devices_;
  d.gps.serial = {deployment.io.gps.tractor, deployment.io.gps.trailer};
  d.gps.datum = deployment.io.gps.datum;
  d.can.database = &g->database_;
  d.can.transport = transport;
  d.lifecycle = &g->lifecycle_;
  return g;
}

}  // namespace hitch::vehicle_graph
