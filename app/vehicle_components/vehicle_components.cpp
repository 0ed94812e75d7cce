#include "app/vehicle_components/vehicle_components.hpp"

#include <algorithm>
#include <memory>

#include "components/actuator_output/actuator_output.hpp"
#include "components/controllers/set_controllers.hpp"
#include "components/estimator/estimator_component.hpp"
#include "components/lowlevel/lowlevel_component.hpp"
#include "components/reference/reference_component.hpp"
#include "components/safe_stop/safe_stop_component.hpp"
#include "components/vehicle_supervisor/supervisor_component.hpp"

namespace hitch::app {
namespace {

// The received messages the supervisor watches (schemas/hitch.dbc), in the order of
// can_sensor_input's can_status.
constexpr const char* kFeedbackMessages[] = {"TractorSteerFb", "TrailerSteerFb", "HitchAngle", "WheelEncoders"};

}  // namespace

void register_vehicle_components(rt::ComponentRegistry& registry, const vehicle_ports::VehicleSetup& setup,
                                 const VehicleDevices& devices) {
  registry.add("gps_receiver", [&devices] { return std::make_unique<gps_receiver::GpsReceiver>(devices.gps); });
  registry.add("can_sensor_input",
               [&devices] { return std::make_unique<can_sensor_input::CanSensorInput>(devices.can); });
  registry.add("actuator_output", [&devices] { return std::make_unique<actuator_output::ActuatorOutput>(devices.can); });
  registry.add("lowlevel", [&setup] { return std::make_unique<lowlevel::LowlevelComponent>(setup); });
  registry.add("estimator", [&setup] { return std::make_unique<estimator::EstimatorComponent>(setup); });
  registry.add("reference", [&setup] { return std::make_unique<reference::ReferenceComponent>(setup); });
  registry.add("vehicle_supervisor",
               [&setup] { return std::make_unique<vehicle_supervisor::SupervisorComponent>(setup); });
  registry.add("safe_stop", [&setup] { return std::make_unique<safe_stop::SafeStopComponent>(setup); });
  controllers::register_controllers(registry, setup);
  register_controller_restarter(registry, devices.lifecycle);
}

supervisor::SupervisorConfig default_supervisor_config(supervisor::Mode nominal_mode, double planned_speed_mps,
                                                       double corridor_m) {
  supervisor::SupervisorConfig c;
  c.nominal_mode = nominal_mode;
  c.nominal_speed_limit_mps = std::max(c.nominal_speed_limit_mps, 1.2 * planned_speed_mps);
  // The supervisor stops inside the corridor: 80 % of it, its warning band at half.
  c.tracking.corridor_m = 0.8 * corridor_m;
  c.tracking.warning_m = 0.5 * corridor_m;
  c.health.components = {{"estimator", 0.05, 0.0, supervisor::FaultAction::kSafeStop},
                         {"reference", 0.2, 0.0, supervisor::FaultAction::kSafeStop},
                         {"controller", 0.2, 0.0, supervisor::FaultAction::kSafeStop},
                         {"lowlevel", 0.01, 0.0, supervisor::FaultAction::kSafeStop}};
  c.can.required = true;
  c.can.messages.clear();
  for (const char* name : kFeedbackMessages) {
    supervisor::CanMessageConfig message;
    message.name = name;
    c.can.messages.push_back(message);
  }
  return c;
}

}  // namespace hitch::app
