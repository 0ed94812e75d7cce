#pragma once
// The vehicle graph inside a HIL run: the component graph of a deployment file
// (deployments/hil-lockstep.yaml by default, deployments/hil-realtime-inprocess.yaml with
// --realtime) on the runtime, its drivers on the HIL's pseudo-terminals and in-process CAN
// bus, its mission and supervisor from the scenario. In lockstep the HIL sets the runtime's
// simulated clock; a solver_overrun is the runtime's extra execution time, a component_crash
// a runtime component stopped (its watchdog reports it). What the HIL records is read from the
// graph's published outputs and the runtime's health reports.
#include <memory>
#include <string>

#include "contracts/path/path.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "hil/run/vehicle_under_test.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::app {

std::unique_ptr<hil::VehicleUnderTest> make_hil_vehicle(const hil::VehicleContext& context, std::string& error);

// Installs make_hil_vehicle as the HIL's default vehicle (hitch hil run, demo, campaign run).
void install_hil_vehicle();

// The supervisor's configuration for a scenario: nominal mode from `controller`, the corridor,
// the graph's health components and CAN messages, then the scenario's `supervisor.config`.
bool supervisor_config_for(const hil::Scenario& scenario, supervisor::SupervisorConfig& config, std::string& error);

// The vehicle's configuration for a scenario (its controller set, reference, speed and
// supervisor) on `path`, which must outlive it.
bool vehicle_setup_for(const hil::Scenario& scenario, const reference::Path& path, double speed_at_full_valve_mps,
                       vehicle_ports::VehicleSetup& setup, std::string& error);

}  // namespace hitch::app
