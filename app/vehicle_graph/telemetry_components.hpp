#pragma once
// The vehicle graph's telemetry as runtime components: they read the graph's ports and write
// the DDS samples that the bridge's publish components (framework/dds) send. All run on the
// cyclic thread, copy fixed-size structs and never allocate after configure.
//   vehicle_telemetry  ControlCommand (what went to the actuators, the tracking errors, the
//                      active controllers' solve times), VehicleState (each new estimate) and
//                      SupervisorStatus, from the estimator, receivers, supervisor, low-level
//                      loops and controllers
//   plan_telemetry     one body's Plan from its cooperative controller's shared plan, each solve
//                      (parameters body: tractor | trailer, step_ms: the control period)
//   health_report      a component's health as a HealthReport (parameters component, period_ms)
//   graph_events       the runtime's events and the supervisor's on the event topic (parameter
//                      port: the dds binding)
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/dds/dds_bridge.hpp"
#include "framework/dds/dds_settings.hpp"
#include "framework/runtime/registry.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::vehicle_graph {

// What graph_events needs beyond its ports: the bridge and the dds section, and the runtime's
// component names by index (set after the runtime is built, before it is activated). The
// figures vehicle_telemetry keeps for the run's summary (relaxed atomics: read by hitch run's
// main thread when the graph has stopped).
struct TelemetryContext {
  dds::DdsBridge* bridge = nullptr;
  const dds::DdsSettings* dds = nullptr;
  std::vector<std::string> component_names;
  std::atomic<std::uint64_t> control_samples{0};    // the newest sample an active controller stepped
  std::atomic<bool> estimator_started{false};
  std::atomic<supervisor::Mode> mode{supervisor::Mode::kIdle};
  std::atomic<std::uint64_t> supervisor_events_dropped{0};
  const char* component_name(std::size_t index) const noexcept {
    return index < component_names.size() ? component_names[index].c_str() : "runtime";
  }
};

void register_telemetry_components(rt::ComponentRegistry& registry, const vehicle_ports::VehicleSetup& setup,
                                   TelemetryContext& context);

}  // namespace hitch::vehicle_graph
