#include "app/vehicle_graph/telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "contracts/supervisor/fault.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::vehicle_graph {
namespace {

hitch_msg_GpsStatus gps_status(const vehicle_ports::GpsFixSample& fix, std::int64_t now_ns) {
  hitch_msg_GpsStatus s{};
  s.fix_quality = static_cast<std::uint8_t>(fix.quality);
  s.satellites = fix.satellites;
  s.fix_age_s = fix.fix_age_s(now_ns);
  return s;
}

}  // namespace

hitch_msg_VehicleState vehicle_state_sample(const vehicle_ports::EstimateSample& estimate,
                                            const vehicle_ports::GpsFixSample& tractor_fix,
                                            const vehicle_ports::GpsFixSample& trailer_fix, double speed_mps,
                                            double hitch_angle_rad, std::int64_t now_ns, std::uint32_t sample) {
  hitch_msg_VehicleState s{};
  s.stamp_ns = now_ns;
  s.sample = sample;
  const auto& x = estimate.state;
  s.tractor_x_m = x[0];
  s.tractor_y_m = x[1];
  s.tractor_yaw_rad = x[2];
  s.trailer_x_m = x[3];
  s.trailer_y_m = x[4];
  s.trailer_yaw_rad = x[5];
  s.hitch_angle_rad = hitch_angle_rad;
  s.speed_mps = speed_mps;
  s.slip_mu = x[6];
  s.slip_kappa = x[7];
  s.slip_eta = x[8];
  for (int i = 0; i < 9; ++i) s.std_dev[i] = estimate.std_dev[static_cast<std::size_t>(i)];
  s.estimator_status = static_cast<std::uint8_t>(estimate.status);
  s.tractor_gps = gps_status(tractor_fix, now_ns);
  s.trailer_gps = gps_status(trailer_fix, now_ns);
  return s;
}

hitch_msg_ControlCommand control_command_sample(const vehicle_ports::ActuatorCommandSample& sent,
                                                const std::array<double, 2>& tracking_error_m, const SolveTimes& solves,
                                                std::int64_t now_ns, std::uint32_t sample) {
  hitch_msg_ControlCommand c{};
  c.stamp_ns = now_ns;
  c.sample = sample;
  c.tractor_steer_rad = sent.tractor_steer_rad;
  c.trailer_steer_rad = sent.trailer_steer_rad;
  c.speed_mps = sent.speed_setpoint_mps;
  c.tractor_tracking_error_m = tracking_error_m[0];
  c.trailer_tracking_error_m = tracking_error_m[1];
  c.tractor_solve_us = solves.us[0];
  c.trailer_solve_us = solves.us[1];
  c.tractor_solver_status = solves.status[0];
  c.trailer_solver_status = solves.status[1];
  return c;
}

hitch_msg_SupervisorStatus supervisor_status_sample(const supervisor::SupervisorOutput& output, std::int64_t now_ns) {
  hitch_msg_SupervisorStatus s{};
  s.source = hitch_msg_SUPERVISOR_GRAPH;
  s.stamp_ns = now_ns;
  dds::copy_bounded(s.mode, supervisor::to_string(output.mode));
  for (int f = 0; f < supervisor::kFaultCount && s.active_fault_count < hitch_msg_kMaxActiveFaults; ++f) {
    if (!output.held_faults.test(static_cast<std::size_t>(f))) continue;
    const auto fault = static_cast<supervisor::Fault>(f);
    dds::copy_bounded(s.active_faults[s.active_fault_count], supervisor::to_string(fault));
    char reason[96];
    std::snprintf(reason, sizeof reason, "%s%s%s", supervisor::monitor_name(fault),
                  output.latched_faults.test(static_cast<std::size_t>(f)) ? ", latched" : "",
                  output.active_faults.test(static_cast<std::size_t>(f)) ? "" : ", clearing");
    dds::copy_bounded(s.reasons[s.active_fault_count], reason);
    ++s.active_fault_count;
  }
  s.engaged = supervisor::is_tracking(output.mode) || output.mode == supervisor::Mode::kSafeStop;
  s.standby_stop_active = false;  // the standby stop is the supervisor process's, never the graph's
  return s;
}

hitch_msg_Plan plan_sample(const vehicle_ports::PlanSample& plan, hitch_msg_PlanSource source, std::uint8_t solver_status,
                           std::int64_t now_ns, std::uint32_t sample, double step_s) {
  hitch_msg_Plan p{};
  p.source = source;
  p.sample = sample;
  p.stamp_ns = now_ns;
  p.step_s = step_s;
  // The whole planned trajectory of the body (the first input applied now), as the
  // distributed partner receives it; a horizon longer than the message's is cut there.
  const int capacity = static_cast<int>(sizeof p.steer_rad / sizeof p.steer_rad[0]);
  const int steps = plan.valid ? std::clamp(plan.steps, 0, std::min(capacity, vehicle_ports::kMaxPlan)) : 0;
  for (int i = 0; i < steps; ++i) p.steer_rad[i] = plan.steering_rad[static_cast<std::size_t>(i)];
  p.steps = static_cast<std::uint16_t>(steps);
  p.solver_status = solver_status;
  return p;
}

void shift_plan(hitch_msg_Plan& plan) noexcept {
  if (plan.steps == 0) return;
  // The last input is held, as the stack's own shifted warm start does.
  for (std::uint16_t i = 0; i + 1 < plan.steps; ++i) plan.steer_rad[i] = plan.steer_rad[i + 1];
  plan.stamp_ns += static_cast<std::int64_t>(std::llround(plan.step_s * 1e9));
  ++plan.sample;
}

hitch_msg_HealthReport health_report_sample(const char* component, const rt::ComponentHealth& health,
                                            std::int64_t period_ns, std::int64_t now_ns) {
  hitch_msg_HealthReport h{};
  dds::copy_bounded(h.component, component);
  h.stamp_ns = now_ns;
  h.period_ns = period_ns;
  h.exec_last_ns = health.last_exec_ns;
  // ComponentHealth keeps last and max, no mean: the last stands in for it.
  h.exec_mean_ns = health.last_exec_ns;
  h.exec_max_ns = health.max_exec_ns;
  h.overruns = health.overruns;
  h.cycle_slips = health.cycle_slips;
  h.watchdog_expiries = health.watchdog_expiries;
  h.persistent_overrun = health.persistent_overrun;
  h.heartbeat = health.steps;
  h.lifecycle_state = static_cast<std::uint8_t>(health.state);
  return h;
}

hitch_msg_Event runtime_event_sample(const rt::Event& event, const char* component_name) {
  hitch_msg_Event e{};
  e.stamp_ns = event.time_ns;
  dds::copy_bounded(e.source, component_name);
  switch (event.kind) {
    case rt::EventKind::watchdog_recovered:
    case rt::EventKind::input_fresh:
    case rt::EventKind::component_recovered: e.severity = hitch_msg_EVENT_INFO; break;
    case rt::EventKind::watchdog_expired:
    case rt::EventKind::component_error:
    case rt::EventKind::persistent_overrun: e.severity = hitch_msg_EVENT_ERROR; break;
    default: e.severity = hitch_msg_EVENT_WARNING; break;
  }
  e.code = 100 + static_cast<std::uint32_t>(event.kind);
  const std::string_view kind = rt::to_string(event.kind);
  std::snprintf(e.text, sizeof e.text, "%.*s %s %.3f ms%s", static_cast<int>(kind.size()), kind.data(), component_name,
                static_cast<double>(event.measured_ns) * 1e-6, event.cooperative ? " (cooperative)" : "");
  return e;
}

hitch_msg_Event supervisor_event_sample(const supervisor::SupervisorEvent& event, std::int64_t now_ns) {
  hitch_msg_Event e{};
  e.stamp_ns = now_ns;
  dds::copy_bounded(e.source, "supervisor");
  e.code = 200 + static_cast<std::uint32_t>(event.kind);
  const bool stop = event.to == supervisor::Mode::kSafeStop || event.to == supervisor::Mode::kStopped;
  e.severity = event.kind == supervisor::SupervisorEventKind::kModeChange && stop ? hitch_msg_EVENT_CRITICAL
               : event.kind == supervisor::SupervisorEventKind::kFaultRaised        ? hitch_msg_EVENT_WARNING
                                                                                    : hitch_msg_EVENT_INFO;
  if (event.kind == supervisor::SupervisorEventKind::kModeChange) {
    std::snprintf(e.text, sizeof e.text, "mode %s -> %s: %s", supervisor::to_string(event.from),
                  supervisor::to_string(event.to), event.reason);
  } else {
    std::snprintf(e.text, sizeof e.text, "%s %s (%s%s%s) value %.3g threshold %.3g",
                  supervisor::to_string(event.kind), event.has_fault ? supervisor::to_string(event.fault) : event.reason,
                  event.monitor, event.subject[0] != '\0' ? ", " : "", event.subject, event.value, event.threshold);
  }
  return e;
}

}  // namespace hitch::vehicle_graph
