#include "hil/run/vehicle_side.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "supervisor/estimate_adapter.hpp"

namespace hitch::hil {
namespace {

// Measures solve times for the statistics; nothing the run computes depends on it.
class WallClock final : public ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};
const WallClock kWallClock;

control_stack::ControllerSetKind stack_kind(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kCentralized: return control_stack::ControllerSetKind::kCentralized;
    case ControllerKind::kDecentralized: return control_stack::ControllerSetKind::kDecentralized;
    case ControllerKind::kCooperative: break;
  }
  return control_stack::ControllerSetKind::kCooperative;
}

supervisor::Mode nominal_mode(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kCentralized: return supervisor::Mode::kCentralized;
    case ControllerKind::kDecentralized: return supervisor::Mode::kDecentralized;
    case ControllerKind::kCooperative: break;
  }
  return supervisor::Mode::kCooperative;
}

GraphComponent graph_component(const char* name) {
  return component_from_string(name).value_or(GraphComponent::kTractor);
}

supervisor::SolverSlot solver_slot(GraphComponent c) {
  switch (c) {
    case GraphComponent::kTrailer: return supervisor::SolverSlot::kTrailer;
    case GraphComponent::kCentralized: return supervisor::SolverSlot::kCentralized;
    case GraphComponent::kEstimator: return supervisor::SolverSlot::kEstimator;
    default: break;
  }
  return supervisor::SolverSlot::kTractor;
}

bool finite_fix(const AntennaDelivery& a) { return a.x_m && a.y_m && std::isfinite(*a.x_m) && std::isfinite(*a.y_m); }

}  // namespace

supervisor::SupervisorConfig supervisor_config_for(const Scenario& scenario) {
  supervisor::SupervisorConfig c;
  c.nominal_mode = nominal_mode(scenario.controller);
  c.nominal_speed_limit_mps = std::max(c.nominal_speed_limit_mps, 1.2 * scenario.speed_mps);
  // The supervisor stops inside the HIL's corridor: 80 % of it, its warning band at half.
  c.tracking.corridor_m = 0.8 * scenario.corridor_m;
  c.tracking.warning_m = 0.5 * scenario.corridor_m;
  c.health.components = {{"estimator", 0.05, 0.0, supervisor::FaultAction::kSafeStop},
                         {"reference", 0.2, 0.0, supervisor::FaultAction::kSafeStop},
                         {"controller", 0.2, 0.0, supervisor::FaultAction::kSafeStop},
                         {"lowlevel", 0.01, 0.0, supervisor::FaultAction::kSafeStop}};
  c.can.required = true;
  c.can.messages.clear();
  for (int m = 0; m < kReceivedCanMessages; ++m) {
    supervisor::CanMessageConfig message;
    message.name = to_string(static_cast<CanMessage>(m));
    c.can.messages.push_back(message);
  }
  return c;
}

std::unique_ptr<VehicleSide> VehicleSide::create(const reference::Path& path, const Scenario& scenario,
                                                 std::string& error) {
  std::unique_ptr<VehicleSide> v(new VehicleSide());
  v->path_ = &path;
  v->scenario_ = &scenario;
  control_stack::ControlStackConfig config;
  config.controller = stack_kind(scenario.controller);
  config.reference_mode = scenario.reference;
  config.planned_speed_mps = scenario.speed_mps;
  config.lowlevel_sample_s = 0.01;
  v->stack_ = control_stack::ControlStack::create(path, config, error);
  if (!v->stack_) {
    error = "control stack: " + error;
    return nullptr;
  }
  v->supervisor_ = supervisor::Supervisor::create(supervisor_config_for(scenario), &path, error);
  if (!v->supervisor_) {
    error = "supervisor: " + error;
    return nullptr;
  }
  // The brake at the path's end starts where the speed lag (0.5 s) and the 0.5 m/s^2 ramp of
  // the safe-stop controller bring the vehicle to rest at the end.
  const double v_mps = scenario.speed_mps;
  v->braking_distance_m_ = v_mps * 0.5 + v_mps * v_mps / (2.0 * 0.5);
  v->speed_setpoint_mps_ = scenario.speed_mps;
  v->stack_->set_speed_setpoint(scenario.speed_mps);
  return v;
}

std::optional<control_stack::SteeringCommands> VehicleSide::sense(const SensorDelivery& d, bool lowlevel_crashed) {
  control_stack::SensorChannels channels;
  channels.delta_t_rad = d.delta_t_rad;
  channels.delta_i_rad = d.delta_i_rad;
  channels.hitch_angle_rad = d.hitch_angle_rad;
  channels.speed_mps = d.speed_mps;
  // The driver holds each channel's newest frame; the supervisor reads those raw values.
  auto& m = inputs_.measured;
  if (d.delta_t_rad) m.tractor_steering_rad = *d.delta_t_rad;
  if (d.delta_i_rad) m.trailer_steering_rad = *d.delta_i_rad;
  if (d.hitch_angle_rad) m.hitch_angle_rad = *d.hitch_angle_rad;
  if (d.speed_mps) m.speed_mps = *d.speed_mps;
  if (d.delta_t_rad) last_channels_.delta_t_rad = d.delta_t_rad;
  if (d.delta_i_rad) last_channels_.delta_i_rad = d.delta_i_rad;
  if (d.hitch_angle_rad) last_channels_.hitch_angle_rad = d.hitch_angle_rad;
  if (d.speed_mps) last_channels_.speed_mps = d.speed_mps;
  if (lowlevel_crashed) return std::nullopt;
  loop_commands_ = stack_->sense_step(channels);
  ++heartbeats_[static_cast<std::size_t>(HealthSlot::kLowlevel)];
  return loop_commands_;
}

bool VehicleSide::gps(double t_s, const GpsDelivery& d, double extra_ms, bool crashed, double dt_s) {
  control_stack::GpsFrame frame;
  const AntennaDelivery* antennas[2] = {&d.tractor, &d.trailer};
  for (std::size_t b = 0; b < 2; ++b) {
    if (!finite_fix(*antennas[b])) continue;  // the GPS driver refuses a fix without finite coordinates
    last_fix_s_[b] = t_s;
    last_quality_[b] = antennas[b]->quality;
    (b == 0 ? frame.tractor : frame.trailer) = nmhe::PlanarFix{*antennas[b]->x_m, *antennas[b]->y_m};
  }
  pending_dt_s_ += dt_s;
  if (crashed) return false;
  auto& slot = solvers_[static_cast<std::size_t>(supervisor::SolverSlot::kEstimator)];
  if (!started_) {
    started_ = stack_->start(frame, last_channels_) != nmhe::NmheStatus::kInitializing;
    pending_dt_s_ = 0.0;
    return started_;
  }
  slot.present = true;
  ++slot.heartbeat;
  slot.solve_time_s = extra_ms * 1e-3;
  slot.overrun = extra_ms > kEstimatorDeadlineMs;
  if (slot.overrun) return false;  // the update came too late: discarded
  const auto status = stack_->gps_step(frame, pending_dt_s_);
  pending_dt_s_ = 0.0;
  (void)status;  // judged by the estimator monitor from the estimate itself
  ++heartbeats_[static_cast<std::size_t>(HealthSlot::kEstimator)];
  // The estimate flags a gated fix per frame, not per antenna: an antenna whose fix was in the
  // frame and whose accepted-fix age did not restart is the one that jumped.
  const auto& estimate = stack_->estimator_estimate();
  const double fix_age_s[2] = {estimate.tractor_fix_age_s, estimate.trailer_fix_age_s};
  for (std::size_t b = 0; b < 2; ++b) {
    const bool offered = b == 0 ? frame.tractor.has_value() : frame.trailer.has_value();
    jump_rejected_[b] = estimate.gps_outlier_rejected && offered && !(fix_age_s[b] < 1e-9);
  }
  return true;
}

ControlTickResult VehicleSide::control(const FaultInjector& faults) {
  ControlTickResult r;
  if (faults.crashed(GraphComponent::kReference)) return r;
  ++heartbeats_[static_cast<std::size_t>(HealthSlot::kReference)];
  const auto& set = stack_->controllers();
  bool any_crashed = false;
  bool any_missed = false;
  for (int i = 0; i < set.component_count(); ++i) {
    const GraphComponent c = graph_component(set.component_name(i));
    any_crashed = any_crashed || faults.crashed(c);
    const double extra_ms = faults.solve_extra_ms(c);
    r.simulated_solve_ms = std::max(r.simulated_solve_ms, extra_ms);
    r.missed_deadline[static_cast<std::size_t>(c)] = extra_ms > kSolverDeadlineMs;
    any_missed = any_missed || extra_ms > kSolverDeadlineMs;
  }
  if (any_crashed) {
    r.missed_deadline = {};
    return r;  // a crashed solver publishes nothing: the loops keep the last references
  }
  ++heartbeats_[static_cast<std::size_t>(HealthSlot::kController)];
  r.sample = any_missed ? stack_->control_step_overrun(&kWallClock) : stack_->control_step(&kWallClock);
  r.solved = r.sample.source != control_stack::SteeringSource::kExternal;
  if (!r.solved) r.missed_deadline = {};
  for (int i = 0; r.solved && i < set.component_count(); ++i) {
    const GraphComponent c = graph_component(set.component_name(i));
    auto& slot = solvers_[static_cast<std::size_t>(solver_slot(c))];
    slot.present = true;
    ++slot.heartbeat;
    slot.status = r.sample.steering.status;
    slot.overrun = r.missed_deadline[static_cast<std::size_t>(c)];
    slot.solve_time_s = faults.solve_extra_ms(c) * 1e-3;
  }
  if (r.sample.tractor_progress_m >= path_->length_m() - braking_distance_m_) path_complete_ = true;
  return r;
}

void VehicleSide::fill_inputs(double t_s, const CanCounters& can) {
  auto& in = inputs_;
  for (std::size_t b = 0; b < 2; ++b) {
    in.gps[b].has_fix = last_fix_s_[b] >= 0.0;
    in.gps[b].fix_age_s = in.gps[b].has_fix ? t_s - last_fix_s_[b] : supervisor::kNever;
    in.gps[b].quality = last_quality_[b];
    in.gps[b].jump_rejected = jump_rejected_[b];
  }
  jump_rejected_ = {false, false};
  if (started_) {
    in.estimator = supervisor::to_estimator_input(stack_->estimator_estimate(),
                                                  heartbeats_[static_cast<std::size_t>(HealthSlot::kEstimator)]);
    const auto& pose = stack_->estimate().pose;
    in.tracking_error_m[0] = path_->closest(pose(0), pose(1)).distance_m;
    in.tracking_error_m[1] = path_->closest(pose(3), pose(4)).distance_m;
  }
  in.solvers = solvers_;
  in.commands.tractor_steering_rad = loop_commands_.delta_t_rad;
  in.commands.trailer_steering_rad = loop_commands_.delta_i_rad;
  in.commands.speed_setpoint_mps = scenario_->speed_mps;
  for (int i = 0; i < kHealthSlots; ++i) {
    auto& h = in.components[static_cast<std::size_t>(i)];
    h.present = true;
    h.health.state = rt::LifecycleState::active;
    h.health.steps = heartbeats_[static_cast<std::size_t>(i)];
  }
  in.can.present = true;
  in.can.bus_off = can.bus_off;
  for (int m = 0; m < kReceivedCanMessages; ++m) {
    const auto& counters = can.messages[static_cast<std::size_t>(m)];
    auto& message = in.can.messages[static_cast<std::size_t>(m)];
    message.present = true;
    message.age_s = counters.received_once ? t_s - counters.last_valid_s : supervisor::kNever;
    message.checksum_failures = counters.checksum_failures;
  }
  in.operator_input = {};
  in.operator_input.engage = !engaged_;
  in.operator_input.nominal_mode = nominal_mode(scenario_->controller);
  in.operator_input.path_complete = path_complete_;
  engaged_ = true;
}

void VehicleSide::apply(const supervisor::SupervisorOutput& out) {
  using supervisor::ControllerSet;
  switch (out.controllers) {
    case ControllerSet::kCooperative:
    case ControllerSet::kCentralized:
    case ControllerSet::kDecentralized: {
      if (stack_->references_held()) stack_->release_references();
      const auto kind = out.controllers == ControllerSet::kCentralized     ? control_stack::ControllerSetKind::kCentralized
                        : out.controllers == ControllerSet::kDecentralized ? control_stack::ControllerSetKind::kDecentralized
                                                                           : control_stack::ControllerSetKind::kCooperative;
      stack_->select(kind);
      speed_setpoint_mps_ = std::min(scenario_->speed_mps, out.speed_limit_mps);
      break;
    }
    case ControllerSet::kSafeStop:
    case ControllerSet::kHold: {
      control_stack::SteeringReferences held;
      held.tractor_rad = out.safe_stop.tractor_steering_rad;
      held.trailer_rad = out.safe_stop.trailer_steering_rad;
      held.status = ocp::SolveStatus::kSuccess;
      stack_->hold_references(held);
      speed_setpoint_mps_ = out.controllers == ControllerSet::kHold ? 0.0 : out.safe_stop.speed_setpoint_mps;
      break;
    }
    case ControllerSet::kNone:
      stack_->hold_references(stack_->steering_references());
      speed_setpoint_mps_ = 0.0;
      break;
  }
  stack_->set_speed_setpoint(speed_setpoint_mps_);
}

ActuatorCommand VehicleSide::supervise(double t_s, const CanCounters& can) {
  fill_inputs(t_s, can);
  output_ = supervisor_->step(inputs_, t_s);
  apply(output_);
  ActuatorCommand sent;
  const bool tracking = supervisor::is_tracking(output_.mode);
  sent.delta_t_rad = tracking ? output_.tractor_steering_cmd_rad : loop_commands_.delta_t_rad;
  sent.delta_i_rad = tracking ? output_.trailer_steering_cmd_rad : loop_commands_.delta_i_rad;
  sent.speed_mps = speed_setpoint_mps_;
  return sent;
}

}  // namespace hitch::hil
