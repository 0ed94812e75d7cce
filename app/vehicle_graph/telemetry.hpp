#pragma once
// The vehicle graph's port samples (components/vehicle_ports) as DDS samples (schemas/*.idl).
// Plain copies into fixed-size structs: nothing here allocates, so the converters run on the
// real-time thread.
#include <array>
#include <cstdint>

#include "components/vehicle_ports/vehicle_ports.hpp"
#include "framework/dds/topics.hpp"
#include "framework/runtime/event.hpp"
#include "framework/runtime/health.hpp"
#include "supervisor/supervisor.hpp"
#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::vehicle_graph {

// Estimate, slips, their standard deviations and both receivers' status.
hitch_msg_VehicleState vehicle_state_sample(const vehicle_ports::EstimateSample& estimate,
                                            const vehicle_ports::GpsFixSample& tractor_fix,
                                            const vehicle_ports::GpsFixSample& trailer_fix, double speed_mps,
                                            double hitch_angle_rad, std::int64_t now_ns, std::uint32_t sample);

// What the supervisor sends to the actuators this tick, the tracking errors it judged (by body)
// and the active controllers' solve times [us] and status.
struct SolveTimes {
  std::array<std::uint32_t, 2> us{};  // tractor, trailer
  std::array<std::uint8_t, 2> status{};
};
hitch_msg_ControlCommand control_command_sample(const vehicle_ports::ActuatorCommandSample& sent,
                                                const std::array<double, 2>& tracking_error_m, const SolveTimes& solves,
                                                std::int64_t now_ns, std::uint32_t sample);

hitch_msg_SupervisorStatus supervisor_status_sample(const supervisor::SupervisorOutput& output, std::int64_t now_ns);

// The plan of one body: a cooperative controller's whole planned steering trajectory
// (15 inputs over the 3 s horizon, the first applied from this sample on), step_s apart (the
// control period, which is the NMPC's interval, 0.2 s).
hitch_msg_Plan plan_sample(const vehicle_ports::PlanSample& plan, hitch_msg_PlanSource source, std::uint8_t solver_status,
                           std::int64_t now_ns, std::uint32_t sample, double step_s);
// The runtime's fallback when the controller misses its deadline: the plan shifted by one step.
void shift_plan(hitch_msg_Plan& plan) noexcept;

hitch_msg_HealthReport health_report_sample(const char* component, const rt::ComponentHealth& health,
                                            std::int64_t period_ns, std::int64_t now_ns);

// "deadline_overrun controller 123.4 ms" and the like, with a severity per kind.
hitch_msg_Event runtime_event_sample(const rt::Event& event, const char* component_name);
// "mode COOPERATIVE -> SAFE_STOP: gps_dropout (gps_monitor, tractor) value 0.31 threshold 0.25".
hitch_msg_Event supervisor_event_sample(const supervisor::SupervisorEvent& event, std::int64_t now_ns);

}  // namespace hitch::vehicle_graph
