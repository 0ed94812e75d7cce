#pragma once
// The vehicle's configuration that the graph's components are built with: the mission's path
// and the settings of the estimator, reference, controllers, low-level loops and supervisor.
// Read-only after the composition has filled it in (app/vehicle_graph), and outliving every
// component; no component keeps state in it.
#include "components/control_stack/control_stack.hpp"
#include "contracts/path/path.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::vehicle_ports {

struct VehicleSetup {
  const reference::Path* path = nullptr;
  control_stack::ControlStackConfig stack{};  // estimator, reference, NMPC and low-level settings
  supervisor::SupervisorConfig supervisor{};
  double planned_speed_mps = 1.0;
  double speed_at_full_valve_mps = 2.5;  // the hydrostat's speed at 100 % valve (feed-forward)
};

}  // namespace hitch::vehicle_ports
