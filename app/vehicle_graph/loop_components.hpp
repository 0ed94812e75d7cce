#pragma once
// The vehicle loop's phases as runtime components, so a deployment file lays out the graph:
//   vehicle_inputs      the drivers: both RTK receivers' serial lines and the CAN sensor frames;
//   vehicle_estimator   the low-level loops' sample and the NMHE when new fixes came
//                       (output `state`: VehicleState, at each estimator update);
//   vehicle_supervisor  the supervisor's step, its output applied, the actuator commands sent
//                       (outputs `command`: ControlCommand, what was sent; `status`:
//                       SupervisorStatus; its events go to graph_events); input
//                       `operator_request` (supervisor::OperatorInput, from operator_commands)
//                       is handed to VehicleLoop::request before the step;
//   vehicle_controller  one NMPC sample; meant to run as a worker (a deadline budget): outputs
//                       `tractor_plan` / `trailer_plan` (Plan) whose fallback is the previous
//                       plan shifted by one sample;
//   health_report       a component's `health` as a HealthReport (parameters: component, period_ms);
//   graph_events        (events: true) the runtime's and the supervisor's events onto the DDS
//                       Event topic (parameters: port, a publish binding).
// Declare vehicle_controller after the other three: a worker holds the loop while it solves
// (graph_context.hpp), so the cyclic phases of its release tick run before it.
#include "app/vehicle_graph/graph_context.hpp"
#include "framework/runtime/registry.hpp"

namespace hitch::vehicle_graph {

// Registers the types above; context must outlive every component created.
void register_vehicle_graph_components(rt::ComponentRegistry& registry, GraphContext& context);

}  // namespace hitch::vehicle_graph
