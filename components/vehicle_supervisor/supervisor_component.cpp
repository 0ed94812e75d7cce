#include "components/vehicle_supervisor/supervisor_component.hpp"

#include <cstddef>
#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

namespace hitch::vehicle_supervisor {
namespace {

using supervisor::ControllerSet;
using supervisor::Mode;
using supervisor::SolverSlot;

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

std::size_t slot(SolverSlot s) { return static_cast<std::size_t>(s); }

// The component names the supervisor's sources have in the deployments (deployments/*.yaml).
constexpr const char* kSourceNames[] = {"cooperative_tractor", "cooperative_trailer", "centralized", "decentralized",
                                        "estimator"};

}  // namespace

SupervisorComponent::SupervisorComponent(const vehicle_ports::VehicleSetup& setup)
    : setup_(setup), controllers_{&cooperative_tractor, &cooperative_trailer, &centralized, &decentralized} {
  // Replay compares these fields of the status and the events: they have padding, and their
  // texts are static strings named by their address, which differs between processes.
#define HITCH_FIELD(T, f) offsetof(T, f), sizeof(T::f)
  using Out = supervisor::SupervisorOutput;
  using Stop = supervisor::SafeStopProfile;
  const std::size_t stop = offsetof(Out, safe_stop);
  for (const auto& [offset, size] : {std::pair{HITCH_FIELD(Out, mode)}, std::pair{HITCH_FIELD(Out, controllers)},
                                     std::pair{HITCH_FIELD(Out, mode_since_s)}, std::pair{HITCH_FIELD(Out, speed_limit_mps)},
                                     std::pair{HITCH_FIELD(Out, estimate_valid)},
                                     std::pair{HITCH_FIELD(Out, tractor_steering_cmd_rad)},
                                     std::pair{HITCH_FIELD(Out, trailer_steering_cmd_rad)},
                                     std::pair{HITCH_FIELD(Out, commands_clamped)}, std::pair{HITCH_FIELD(Out, safe_stop_active)},
                                     std::pair{HITCH_FIELD(Out, speed_valve_closed)},
                                     std::pair{HITCH_FIELD(Out, hitch_angle_from_estimate)},
                                     std::pair{HITCH_FIELD(Out, speed_from_estimate)},
                                     std::pair{HITCH_FIELD(Out, estimated_speed_mps)}, std::pair{HITCH_FIELD(Out, active_faults)},
                                     std::pair{HITCH_FIELD(Out, held_faults)}, std::pair{HITCH_FIELD(Out, latched_faults)},
                                     std::pair{HITCH_FIELD(Out, stop_requested_at_s)},
                                     std::pair{HITCH_FIELD(Out, stop_request_speed_mps)},
                                     std::pair{HITCH_FIELD(Out, standstill_at_s)}, std::pair{HITCH_FIELD(Out, stop_distance_m)},
                                     std::pair{HITCH_FIELD(Out, events_dropped)}}) {
    status.replay_compares(offset, size);
  }
  for (const auto& [offset, size] : {std::pair{HITCH_FIELD(Stop, held_tractor_steering_rad)},
                                     std::pair{HITCH_FIELD(Stop, held_trailer_steering_rad)},
                                     std::pair{HITCH_FIELD(Stop, speed_setpoint_mps)}, std::pair{HITCH_FIELD(Stop, emergency)},
                                     std::pair{HITCH_FIELD(Stop, standstill)}}) {
    status.replay_compares(stop + offset, size);
  }
  using Events = vehicle_ports::SupervisorEventsSample;
  using Event = supervisor::SupervisorEvent;
  events.replay_compares(HITCH_FIELD(Events, count));
  events.replay_compares(HITCH_FIELD(Events, dropped));
  for (std::size_t i = 0; i < static_cast<std::size_t>(vehicle_ports::kEventsPerStep); ++i) {
    const std::size_t at = offsetof(Events, events) + i * sizeof(Event);
    for (const auto& [offset, size] : {std::pair{HITCH_FIELD(Event, kind)}, std::pair{HITCH_FIELD(Event, t_s)},
                                       std::pair{HITCH_FIELD(Event, from)}, std::pair{HITCH_FIELD(Event, to)},
                                       std::pair{HITCH_FIELD(Event, has_fault)}, std::pair{HITCH_FIELD(Event, fault)},
                                       std::pair{HITCH_FIELD(Event, action)}, std::pair{HITCH_FIELD(Event, value)},
                                       std::pair{HITCH_FIELD(Event, threshold)}}) {
      events.replay_compares(at + offset, size);
    }
  }
#undef HITCH_FIELD
}
SupervisorComponent::~SupervisorComponent() = default;

void SupervisorComponent::on_graph_names(const std::vector<std::string>& names) {
  for (std::size_t s = 0; s < kSources; ++s) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] != kSourceNames[s]) continue;
      source_index_[s] = static_cast<std::uint16_t>(i);
      source_known_[s] = true;
    }
  }
}

rt::ReturnCode SupervisorComponent::on_configure(const YAML::Node&, std::uint64_t) {
  if (setup_.path == nullptr || !(setup_.speed_at_full_valve_mps > 0.0)) return rt::ReturnCode::error;
  std::string error;
  supervisor_ = supervisor::Supervisor::create(setup_.supervisor, error);
  if (!supervisor_) return rt::ReturnCode::error;
  // The stop at the path's end begins where the speed lag (0.5 s) and the safe stop's
  // 0.5 m/s^2 ramp bring the vehicle to rest at the end.
  const double v = setup_.planned_speed_mps;
  braking_distance_m_ = v * 0.5 + v * v / (2.0 * 0.5);
  for (const auto& c : setup_.supervisor.health.components) {
    if (c.name == "controller") controller_timeout_s_ = c.period_s + setup_.supervisor.health.watchdog_margin_s;
  }
  return rt::ReturnCode::ok;
}

rt::ReturnCode SupervisorComponent::step(const rt::StepContext& context) noexcept {
  take_runtime_events(context);
  restart_crashed(context.now_ns);
  take_safe_stop_steering();
  take_controller_results();
  fill_inputs(context.now_ns);
  const supervisor::SupervisorOutput& out = supervisor_->step(inputs_, seconds(context.now_ns));
  apply_and_command(out);
  status.write(out);
  publish_events();
  return rt::ReturnCode::ok;
}

// A solver's release that missed its deadline, or that was skipped because the previous one
// still ran, is a sample that came too late.
void SupervisorComponent::take_runtime_events(const rt::StepContext& context) noexcept {
  for (const rt::Event& e : context.events) {
    if (e.kind != rt::EventKind::deadline_overrun && e.kind != rt::EventKind::cycle_slip) continue;
    for (std::size_t s = 0; s < kSources; ++s) {
      if (!source_known_[s] || source_index_[s] != e.component) continue;
      // Late (past its deadline) or busy (the previous job still runs): the runtime released
      // it, so it is alive, and the sample is judged as an overrun.
      overran_[s] = true;
    }
  }
}

void SupervisorComponent::restart_crashed(std::int64_t now_ns) noexcept {
  static_assert(static_cast<int>(kDecentralized) + 1 == vehicle_ports::kControllerComponents);
  for (std::size_t s = 0; s < vehicle_ports::kControllerComponents; ++s) {
    const auto* port = controllers_[s];
    if (!port->connected()) continue;
    const std::uint64_t samples = port->value().samples;
    if (!alive_seen_[s] || samples != alive_samples_[s] || overran_[s]) {
      alive_seen_[s] = true;
      alive_samples_[s] = samples;
      alive_since_ns_[s] = now_ns;
      continue;
    }
    if (seconds(now_ns - alive_since_ns_[s]) <= controller_timeout_s_) continue;
    alive_since_ns_[s] = now_ns;  // a restart that did not bring it back is tried again a timeout later
    if (supervisor_->request_restart(static_cast<int>(s), vehicle_ports::kControllerComponentNames[s], "watchdog",
                                     seconds(now_ns))) {
      ++restart_.requests[s];
    }
  }
  restart.write(restart_);
}

// What the safe-stop component steered in the last step (SAFE_STOP) becomes the references the
// supervisor holds, as a controller's would: the actuator monitor judges them, STOPPED holds
// them, and a resume starts from them.
void SupervisorComponent::take_safe_stop_steering() noexcept {
  const auto& st = safe_stop.value();
  in_safe_stop_steering_ = st;
  if (!held_ || !st.present) return;
  if (std::isfinite(st.tractor_steering_rad) && std::isfinite(st.trailer_steering_rad)) {
    references_tractor_rad_ = st.tractor_steering_rad;
    references_trailer_rad_ = st.trailer_steering_rad;
    references_status_ = ocp::SolveStatus::kSuccess;
    references_valid_ = true;
  } else {
    references_status_ = ocp::SolveStatus::kNonFiniteInput;
  }
}

void SupervisorComponent::take_controller_results() noexcept {
  const ControllerSet now = mode_.controllers;
  const bool tracking = now == ControllerSet::kCooperative || now == ControllerSet::kCentralized ||
                        now == ControllerSet::kDecentralized;
  if (tracking) last_tracking_set_ = now;
  // Outside a tracking mode the solvers of the last tracking set are still judged: a solve
  // that hung keeps reporting after the fallback it caused.
  const ControllerSet set = last_tracking_set_;
  // Each slot's source in the active set, and the references it contributes.
  struct Use {
    Source source;
    SolverSlot slot;
  };
  Use uses[2] = {{kCoopTractor, SolverSlot::kTractor}, {kCoopTrailer, SolverSlot::kTrailer}};
  int n_uses = 0;
  if (set == ControllerSet::kCooperative) {
    n_uses = 2;
  } else if (set == ControllerSet::kCentralized) {
    uses[0] = {kCentralized, SolverSlot::kCentralized};
    n_uses = 1;
  } else if (set == ControllerSet::kDecentralized) {
    uses[0] = {kDecentralized, SolverSlot::kTractor};
    uses[1] = {kDecentralized, SolverSlot::kTrailer};
    n_uses = 2;
  }
  // The controller heartbeat moves when every controller of the active set (any connected
  // one outside a tracking mode) has stepped a sample, or been reported late or busy, since
  // the previous beat: a controller that crashed or was stopped stops it.
  bool all_new = true;
  bool any_new = false;
  int judged = 0;
  for (std::size_t s = 0; s < kDecentralized + 1; ++s) {
    const auto* port = controllers_[s];
    bool in_set = false;
    for (int u = 0; u < n_uses; ++u) in_set = in_set || uses[u].source == s;
    if (!port->connected() || (tracking && !in_set)) continue;
    answered_[s] = answered_[s] || port->value().samples != controller_samples_seen_[s] || overran_[s];
    controller_samples_seen_[s] = port->value().samples;
    all_new = all_new && answered_[s];
    any_new = any_new || answered_[s];
    ++judged;
  }
  if (judged > 0 && (tracking ? all_new : any_new)) {
    ++controller_heartbeat_;
    answered_ = {};
  }

  for (int u = 0; u < n_uses; ++u) {
    const Source source = uses[u].source;
    const auto* port = controllers_[source];
    if (!port->connected()) continue;
    const auto& r = port->value();
    auto& solver = solvers_[slot(uses[u].slot)];
    const bool solved = r.solves != tracks_[source].solves_seen && r.active;
    if (solved || overran_[source]) {
      solver.present = true;
      ++solver.heartbeat;
      solver.overrun = overran_[source];
      if (solved) {
        solver.status = r.status;
        solver.solve_time_s = r.solve_time_s;
      }
    }
    if (tracking && !held_ && (solved || port->updated())) {
      if (r.bodies & vehicle_ports::kControlsTractor) references_tractor_rad_ = r.tractor_rad;
      if (r.bodies & vehicle_ports::kControlsTrailer) references_trailer_rad_ = r.trailer_rad;
      references_status_ = r.status;
      references_valid_ = std::isfinite(references_tractor_rad_) && std::isfinite(references_trailer_rad_);
    }
  }
  for (int u = 0; u < n_uses; ++u) {
    const auto* port = controllers_[uses[u].source];
    if (port->connected()) tracks_[uses[u].source].solves_seen = port->value().solves;
  }
  // The nominal set's controllers while a fallback drives: their releases go on, and one that
  // overruns is judged on its slot, so the vehicle does not return to it while it overruns.
  if (tracking && set != ControllerSet::kCooperative && set != ControllerSet::kCentralized) {
    const Mode nominal = setup_.supervisor.nominal_mode;
    const Use standby[2] = {{nominal == Mode::kCentralized ? kCentralized : kCoopTractor,
                             nominal == Mode::kCentralized ? SolverSlot::kCentralized : SolverSlot::kTractor},
                            {kCoopTrailer, SolverSlot::kTrailer}};
    const int n_standby = nominal == Mode::kCooperative ? 2 : nominal == Mode::kCentralized ? 1 : 0;
    for (int u = 0; u < n_standby; ++u) {
      if (!controllers_[standby[u].source]->connected() || !overran_[standby[u].source]) continue;
      auto& solver = solvers_[slot(standby[u].slot)];
      solver.present = true;
      ++solver.heartbeat;
      solver.overrun = true;
    }
  }
  for (std::size_t s = 0; s < kDecentralized + 1; ++s) overran_[s] = false;
}

void SupervisorComponent::fill_inputs(std::int64_t now_ns) noexcept {
  auto& in = inputs_;
  const auto& e = estimate.value();
  const bool new_estimate = e.updates != estimate_updates_seen_;
  estimate_updates_seen_ = e.updates;
  const vehicle_ports::GpsFixSample* fixes[2] = {&tractor_fix.value(), &trailer_fix.value()};
  for (std::size_t b = 0; b < 2; ++b) {
    in.gps[b].has_fix = fixes[b]->has_fix;
    in.gps[b].fix_age_s = fixes[b]->fix_age_s(now_ns);
    in.gps[b].quality = fixes[b]->quality;
    in.gps[b].jump_rejected = new_estimate && e.jump_rejected[b];
  }
  auto& est_solver = solvers_[slot(SolverSlot::kEstimator)];
  if (new_estimate || overran_[kEstimator]) {
    est_solver.present = true;
    ++est_solver.heartbeat;
    est_solver.overrun = overran_[kEstimator];
    if (overran_[kEstimator]) ++estimator_late_samples_;
  }
  overran_[kEstimator] = false;
  if (e.started) {
    bool finite = e.status != supervisor::EstimatorStatus::kInitializing;
    for (std::size_t i = 0; i < 6; ++i) finite = finite && std::isfinite(e.state[i]);
    if (finite) {
      for (std::size_t i = 0; i < 6; ++i) view_[i] = e.state[i];
      have_view_ = true;
    }
    auto& est = in.estimator;
    est.present = true;
    est.status = e.status;
    est.heartbeat = e.updates;
    est.tractor_position_drms_m = e.tractor_position_drms_m;
    est.trailer_position_drms_m = e.trailer_position_drms_m;
    est.dead_reckoning = e.dead_reckoning;
    est.prior_resets = e.prior_resets;
    est.accepted_fix_age_s = {e.tractor_fix_age_s, e.trailer_fix_age_s};
    est.tractor_x_m = e.state[0];
    est.tractor_y_m = e.state[1];
    est.tractor_yaw_rad = e.state[2];
    est.trailer_x_m = e.state[3];
    est.trailer_y_m = e.state[4];
    est.trailer_yaw_rad = e.state[5];
    est.trailer_slip_eta = e.state[8];
    est.tractor_slip_mu = e.state[6];
    if (have_view_) {
      in.tracking_error_m[0] = setup_.path->closest(view_[0], view_[1]).distance_m;
      in.tracking_error_m[1] = setup_.path->closest(view_[3], view_[4]).distance_m;
    }
  }
  in.solvers = solvers_;
  in.safe_stop = in_safe_stop_steering_;
  in.measured = sensors.value().measured;
  in.commands.tractor_steering_rad = references_tractor_rad_;
  in.commands.trailer_steering_rad = references_trailer_rad_;
  in.commands.speed_setpoint_mps = setup_.planned_speed_mps;
  // The health components' heartbeats, by their configured names.
  const auto& health = setup_.supervisor.health.components;
  for (std::size_t i = 0; i < health.size() && i < in.components.size(); ++i) {
    const std::string_view name = health[i].name;
    auto& h = in.components[i];
    std::uint64_t beat = 0;
    bool present = true;
    if (name == "estimator") {
      // As for the controllers: a release the runtime reported late or busy is alive, and the
      // solver monitor judges it as an overrun, not the watchdog as a crash.
      beat = e.updates + estimator_late_samples_;
    } else if (name == "reference") {
      beat = nodes.value().sample;
    } else if (name == "controller") {
      beat = controller_heartbeat_;
    } else if (name == "lowlevel") {
      beat = lowlevel.value().samples;
    } else {
      present = false;
    }
    h.present = present;
    h.health.state = rt::LifecycleState::active;
    h.health.steps = beat;
  }
  const auto& c = can_status.value();
  in.can = c.can;
  in.actuators = c.actuators;
  // Engaged from the first tick (the HIL spec: "engaged at t = 0"); the commands stay
  // disabled until the estimator has started. The nominal mode goes with that first engage
  // only: later, kIdle keeps the supervisor's, so an operator's mode request stands.
  if (operator_request.updated()) {
    const auto& later = operator_request.value();
    pending_request_.engage = pending_request_.engage || later.engage;
    pending_request_.resume = pending_request_.resume || later.resume;
    pending_request_.acknowledge = pending_request_.acknowledge || later.acknowledge;
    pending_request_.stop = pending_request_.stop || later.stop;
    if (later.nominal_mode != Mode::kIdle) pending_request_.nominal_mode = later.nominal_mode;
  }
  in.operator_input = pending_request_;
  pending_request_ = {};
  if (!engaged_) {
    in.operator_input.engage = true;
    if (in.operator_input.nominal_mode == Mode::kIdle) in.operator_input.nominal_mode = setup_.supervisor.nominal_mode;
  }
  engaged_ = true;
  const auto& n = nodes.value();
  if (n.sample > 0 && n.tractor_progress_m >= setup_.path->length_m() - braking_distance_m_) path_complete_ = true;
  in.operator_input.path_complete = path_complete_;
}

void SupervisorComponent::apply_and_command(const supervisor::SupervisorOutput& out) noexcept {
  double speed_setpoint_mps = 0.0;
  switch (out.controllers) {
    case ControllerSet::kCooperative:
    case ControllerSet::kCentralized:
    case ControllerSet::kDecentralized:
      held_ = false;
      speed_setpoint_mps = std::min(setup_.planned_speed_mps, out.speed_limit_mps);
      break;
    case ControllerSet::kSafeStop:
    case ControllerSet::kHold:
      held_ = true;
      if (out.controllers == ControllerSet::kHold) {
        const double held_t = out.safe_stop.held_tractor_steering_rad;
        const double held_i = out.safe_stop.held_trailer_steering_rad;
        if (std::isfinite(held_t) && std::isfinite(held_i)) {
          references_tractor_rad_ = held_t;
          references_trailer_rad_ = held_i;
          references_status_ = ocp::SolveStatus::kSuccess;
          references_valid_ = true;
        } else {
          references_status_ = ocp::SolveStatus::kNonFiniteInput;
        }
      }
      // SAFE_STOP: the safe-stop component steers after this step (its steering comes back in
      // the next, take_safe_stop_steering).
      speed_setpoint_mps = out.controllers == ControllerSet::kHold ? 0.0 : out.safe_stop.speed_setpoint_mps;
      break;
    case ControllerSet::kNone:
      held_ = true;  // the references as they are
      break;
  }
  const bool started = estimate.value().started;
  const bool tracking = supervisor::is_tracking(out.mode);
  vehicle_ports::ActuatorCommandSample c;
  c.tractor_steer_rad = tracking ? out.tractor_steering_cmd_rad : references_tractor_rad_;
  c.trailer_steer_rad = tracking ? out.trailer_steering_cmd_rad : references_trailer_rad_;
  c.speed_setpoint_mps = speed_setpoint_mps;
  // Feed-forward to the hydrostat: the valve opening that settles at the setpoint.
  c.valve_percent = std::clamp(100.0 * speed_setpoint_mps / setup_.speed_at_full_valve_mps, -100.0, 100.0);
  // Before the start and once stopped the nodes hold and brake.
  const bool stopped = out.mode == Mode::kStopped || out.mode == Mode::kIdle;
  c.enable = started && !stopped;
  if (!c.enable) c.valve_percent = 0.0;
  // vehicle_io::ControllerNodeState: 0 booting, 1 operational, 2 degraded.
  c.node_state = out.mode == Mode::kSafeStop ? 2 : started ? 1 : 0;
  c.references_valid = references_valid_;
  c.status = references_status_;
  c.reference_tractor_rad = references_tractor_rad_;
  c.reference_trailer_rad = references_trailer_rad_;
  command.write(c);
  if (out.mode != mode_.mode || out.controllers != mode_.controllers) ++mode_.changes;
  mode_.mode = out.mode;
  mode_.controllers = out.controllers;
  mode.write(mode_);
}

void SupervisorComponent::publish_events() noexcept {
  events_.count = 0;
  supervisor::SupervisorEvent e{};
  // The rest stays queued in the supervisor for the next step.
  while (events_.count < vehicle_ports::kEventsPerStep && supervisor_->pop_event(e)) {
    events_.events[static_cast<std::size_t>(events_.count++)] = e;
  }
  events.write(events_);
}

}  // namespace hitch::vehicle_supervisor
