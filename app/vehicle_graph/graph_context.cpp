#include "app/vehicle_graph/graph_context.hpp"

#include "components/can_bus/dbc_parser.hpp"

namespace hitch::vehicle_graph {
namespace {

supervisor::Mode nominal_mode(control_stack::ControllerSetKind kind) {
  switch (kind) {
    case control_stack::ControllerSetKind::kCentralized: return supervisor::Mode::kCentralized;
    case control_stack::ControllerSetKind::kDecentralized: return supervisor::Mode::kDecentralized;
    case control_stack::ControllerSetKind::kCooperative: break;
  }
  return supervisor::Mode::kCooperative;
}

}  // namespace

vehicle::VehicleLoopConfig loop_config(const GraphDeployment& deployment) {
  const Mission& m = deployment.mission;
  vehicle::VehicleLoopConfig c;
  c.stack.controller = m.controller;
  c.stack.reference_mode = m.reference;
  c.stack.planned_speed_mps = m.speed_mps;
  c.stack.lowlevel_sample_s = static_cast<double>(deployment.runtime.base_period_ns) * 1e-9;
  c.supervisor = vehicle::default_supervisor_config(nominal_mode(m.controller), m.speed_mps, m.corridor_m);
  c.planned_speed_mps = m.speed_mps;
  c.gps = deployment.io.gps;
  return c;
}

GraphContext::GraphContext(const GraphDeployment& deployment)
    : deployment_(deployment), path_(deployment.mission.start, deployment.mission.segments) {}

std::unique_ptr<GraphContext> GraphContext::create(const GraphDeployment& deployment, const std::string& dbc_path,
                                                   can::CanTransport* transport, dds::DdsBridge* bridge,
                                                   std::string& error) {
  std::unique_ptr<GraphContext> g(new GraphContext(deployment));
  g->bridge_ = bridge;
  if (!can_bus::load_dbc_file(dbc_path, g->database_, error)) {
    error = dbc_path + ": " + error;
    return nullptr;
  }
  if (transport == nullptr) {
    // The kernel filters on what the controller reads: the other nodes' messages.
    g->owned_transport_ =
        vehicle_io::open_can_transport(deployment.io.can, vehicle_io::ids_received_by(g->database_, "HITCH_CTRL"), error);
    if (!g->owned_transport_) return nullptr;
    transport = g->owned_transport_.get();
  }
  vehicle::VehicleLoopConfig config = loop_config(deployment);
  config.timing_clock = &g->timing_clock_;
  try {
    g->loop_ = vehicle::VehicleLoop::create(g->path_, config, g->database_, *transport, error);
  } catch (const std::exception& failure) {
    error = failure.what();
  }
  if (!g->loop_) {
    error = "vehicle loop: " + error;
    return nullptr;
  }
  return g;
}

}  // namespace hitch::vehicle_graph
