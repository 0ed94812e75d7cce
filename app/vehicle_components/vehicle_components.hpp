#pragma once
// The vehicle graph's component types, registered under the names the deployment files use
// (deployments/*.yaml): gps_receiver, can_sensor_input, lowlevel, estimator, reference,
// cooperative_tractor, cooperative_trailer, centralized, decentralized, vehicle_supervisor,
// actuator_output, controller_restarter. The composition hands each its configuration (VehicleSetup) and its
// devices (the serial lines, the CAN bus); both must outlive every component created.
#include "app/vehicle_components/controller_restarter.hpp"
#include "components/can_sensor_input/can_sensor_input.hpp"
#include "components/control_stack/controller_set.hpp"
#include "components/gps_receiver/gps_receiver.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/registry.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::app {

struct VehicleDevices {
  gps_receiver::GpsReceiverDevices gps;
  can_sensor_input::CanDevices can;
  RuntimeLifecycle* lifecycle = nullptr;  // what controller_restarter acts on (null: nothing)
};

void register_vehicle_components(rt::ComponentRegistry& registry, const vehicle_ports::VehicleSetup& setup,
                                 const VehicleDevices& devices);

// The supervisor for this graph: nominal mode and speed, a corridor, the health components
// whose heartbeats it reads (estimator, reference, controller, lowlevel) and the four
// received CAN messages.
supervisor::SupervisorConfig default_supervisor_config(supervisor::Mode nominal_mode, double planned_speed_mps,
                                                       double corridor_m);

}  // namespace hitch::app
