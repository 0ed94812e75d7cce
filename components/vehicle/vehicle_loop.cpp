#include "components/vehicle/vehicle_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "supervisor/estimate_adapter.hpp"

namespace hitch::vehicle {
namespace {

using vehicle_io::MeasuredSignal;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kNsPerMs = 1'000'000;
// The estimator runs at the receivers' 20 Hz: on new fixes at least 40 ms after its last
// step, or 50 ms after it without any (dead reckoning through a dropout keeps the rate).
constexpr std::int64_t kEstimatorMinNs = 40 * kNsPerMs;
constexpr std::int64_t kEstimatorPeriodNs = 50 * kNsPerMs;

enum class Health : std::uint8_t { kEstimator = 0, kReference, kController, kLowlevel };

// The four received messages the supervisor watches, in MeasuredSignal order.
constexpr const char* kFeedbackMessages[vehicle_io::kMeasuredSignalCount] = {"TractorSteerFb", "TrailerSteerFb",
                                                                             "HitchAngle", "WheelEncoders"};
constexpr const char* kActuatorHeartbeats[supervisor::kActuators] = {"HeartbeatTractorSteer",
                                                                     "HeartbeatTrailerSteer", "HeartbeatSpeedValve"};

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

std::size_t slot(Health h) { return static_cast<std::size_t>(h); }

supervisor::SolverSlot solver_slot(LoopComponent c) {
  switch (c) {
    case LoopComponent::kTrailer: return supervisor::SolverSlot::kTrailer;
    case LoopComponent::kCentralized: return supervisor::SolverSlot::kCentralized;
    case LoopComponent::kEstimator: return supervisor::SolverSlot::kEstimator;
    default: break;
  }
  return supervisor::SolverSlot::kTractor;
}

// The controller sets name their solver components "tractor", "trailer" or "centralized".
LoopComponent solver_component(const char* name) {
  const std::string_view n(name);
  if (n == "trailer") return LoopComponent::kTrailer;
  if (n == "centralized") return LoopComponent::kCentralized;
  return LoopComponent::kTractor;
}

control_stack::ControllerSetKind set_of(supervisor::ControllerSet set) {
  switch (set) {
    case supervisor::ControllerSet::kCentralized: return control_stack::ControllerSetKind::kCentralized;
    case supervisor::ControllerSet::kDecentralized: return control_stack::ControllerSetKind::kDecentralized;
    default: break;
  }
  return control_stack::ControllerSetKind::kCooperative;
}

// The value of a message's signal in the receiver's latest accepted frame (NaN if none).
double latest(const can_bus::CanReceiverSet& receivers, std::uint32_t id, const char* signal) {
  const auto* r = receivers.find(id);
  if (r == nullptr || !r->has_value()) return kNaN;
  const int i = r->message().signal_index(signal);
  return i < 0 ? kNaN : r->values()[static_cast<std::size_t>(i)];
}

}  // namespace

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

std::unique_ptr<VehicleLoop> VehicleLoop::create(const reference::Path& path, const VehicleLoopConfig& config,
                                                 const can_bus::CanDatabase& database, can::CanTransport& transport,
                                                 std::string& error) {
  std::unique_ptr<VehicleLoop> v(new VehicleLoop());
  v->path_ = &path;
  v->config_ = config;
  if (config.control_every_ticks < 1 || !(config.speed_at_full_valve_mps > 0.0)) {
    error = "vehicle loop: control_every_ticks must be >= 1 and speed_at_full_valve_mps > 0";
    return nullptr;
  }
  if (error = v->gps_.configure(config.gps); !error.empty()) {
    error = "gps: " + error;
    return nullptr;
  }
  if (error = v->sensors_.configure(database, transport); !error.empty()) {
    error = "can sensors: " + error;
    return nullptr;
  }
  if (error = v->actuators_.configure(database, transport); !error.empty()) {
    error = "can actuators: " + error;
    return nullptr;
  }
  for (std::size_t s = 0; s < vehicle_io::kMeasuredSignalCount; ++s) {
    const auto* message = database.find(kFeedbackMessages[s]);
    if (message == nullptr) {
      error = std::string("can: the DBC lacks ") + kFeedbackMessages[s];
      return nullptr;
    }
    v->can_ids_[s] = message->id;
  }
  for (std::size_t a = 0; a < supervisor::kActuators; ++a) {
    const auto* message = database.find(kActuatorHeartbeats[a]);
    if (message == nullptr) {
      error = std::string("can: the DBC lacks ") + kActuatorHeartbeats[a];
      return nullptr;
    }
    v->heartbeat_ids_[a] = message->id;
  }
  v->stack_ = control_stack::ControlStack::create(path, config.stack, error);
  if (!v->stack_) {
    error = "control stack: " + error;
    return nullptr;
  }
  v->supervisor_ = supervisor::Supervisor::create(config.supervisor, &path, error);
  if (!v->supervisor_) {
    error = "supervisor: " + error;
    return nullptr;
  }
  // The stop at the path's end begins where the speed lag (0.5 s) and the safe stop's
  // 0.5 m/s^2 ramp bring the vehicle to rest at the end.
  const double v_mps = config.planned_speed_mps;
  v->braking_distance_m_ = v_mps * 0.5 + v_mps * v_mps / (2.0 * 0.5);
  v->speed_setpoint_mps_ = v_mps;
  v->stack_->set_speed_setpoint(v_mps);
  return v;
}

void VehicleLoop::begin_tick(std::int64_t now_ns) noexcept {
  report_.now_ns = now_ns;
  report_.channels = {};
  report_.estimator_updated = false;
  report_.estimator_missed_deadline = false;
  report_.estimator_wall_ns = 0;
  report_.control_ran = false;
  report_.solved = false;
  report_.missed_deadline = {};
  report_.simulated_solve_ms = 0.0;
}

void VehicleLoop::poll_inputs(std::int64_t now_ns) noexcept {
  begin_tick(now_ns);
  gps_.poll(now_ns);
  sensors_.poll(now_ns);
}

void VehicleLoop::poll_inputs_lockstep(std::int64_t now_ns, std::uint64_t tractor_lines,
                                       std::uint64_t trailer_lines) noexcept {
  begin_tick(now_ns);
  gps_.poll_lockstep(now_ns, tractor_lines, trailer_lines);
  sensors_.poll(now_ns);
}

void VehicleLoop::estimator_step(std::int64_t now_ns) noexcept {
  // A sample reaches the stack once per frame the link accepted: the sensor window averages
  // samples, so a held value must not count twice. A sensor whose node reports its reading
  // invalid gives NaN (the stack rejects and counts it, the supervisor's NaN monitor sees it).
  // A steering node reports ActuatorState 4 both for an invalid angle sensor and for a stuck
  // cylinder; only the latter also sets NodeState 3 in its heartbeat, and then the angle is
  // still measured.
  std::optional<double>* channels[vehicle_io::kMeasuredSignalCount] = {
      &report_.channels.delta_t_rad, &report_.channels.delta_i_rad, &report_.channels.hitch_angle_rad,
      &report_.channels.speed_mps};
  double* measured[vehicle_io::kMeasuredSignalCount] = {
      &report_.measured.tractor_steering_rad, &report_.measured.trailer_steering_rad,
      &report_.measured.hitch_angle_rad, &report_.measured.speed_mps};
  for (std::size_t s = 0; s < vehicle_io::kMeasuredSignalCount; ++s) {
    const auto m = sensors_.measurement(static_cast<MeasuredSignal>(s), now_ns);
    if (m.accepted == accepted_seen_[s]) continue;
    accepted_seen_[s] = m.accepted;
    const bool actuator_fault = s < 2 && latest(sensors_.receivers(), heartbeat_ids_[s], "NodeState") == 3.0;
    const double value = m.node_reports_fault && !actuator_fault ? kNaN : m.value;
    *channels[s] = value;
    *measured[s] = value;
  }
  inputs_.measured = report_.measured;
  // A stuck sensor the supervisor rides through: the loops and the estimator drop its reading
  // and take the signal from the estimate (the supervisor still judges the raw one).
  if (output_.hitch_angle_from_estimate) report_.channels.hitch_angle_rad.reset();
  if (output_.speed_from_estimate && report_.channels.speed_mps) report_.channels.speed_mps = output_.estimated_speed_mps;
  if (!crashed(LoopComponent::kLowlevel)) {
    stack_->sense_step(report_.channels);
    ++heartbeats_[slot(Health::kLowlevel)];
  }

  if (crashed(LoopComponent::kEstimator)) return;  // a crashed estimator reads nothing
  if (!started_) {
    try_start(now_ns);
    return;
  }
  std::array<bool, 2> new_fix{};
  for (std::size_t b = 0; b < 2; ++b) new_fix[b] = gps_.fix(static_cast<vehicle_io::Antenna>(b)).fixes != fixes_seen_[b];
  const std::int64_t since_ns = now_ns - last_estimator_ns_;
  if (!((new_fix[0] || new_fix[1]) ? since_ns >= kEstimatorMinNs : since_ns >= kEstimatorPeriodNs)) return;
  control_stack::GpsFrame frame;
  for (std::size_t b = 0; b < 2; ++b) {
    if (!new_fix[b]) continue;
    const auto& fix = gps_.fix(static_cast<vehicle_io::Antenna>(b));
    fixes_seen_[b] = fix.fixes;
    (b == 0 ? frame.tractor : frame.trailer) = nmhe::PlanarFix{fix.east_m, fix.north_m};
  }
  pending_dt_ns_ += since_ns;
  last_estimator_ns_ = now_ns;
  const double extra_ms_now = extra_ms(LoopComponent::kEstimator);
  auto& solver = solvers_[static_cast<std::size_t>(supervisor::SolverSlot::kEstimator)];
  solver.present = true;
  ++solver.heartbeat;
  solver.solve_time_s = extra_ms_now * 1e-3;
  solver.overrun = extra_ms_now > config_.estimator_deadline_ms;
  report_.estimator_missed_deadline = solver.overrun;
  if (solver.overrun) return;  // the update came too late: discarded, the next spans both
  const auto* clock = config_.timing_clock;
  const std::int64_t before_ns = clock ? clock->now_ns() : 0;
  stack_->gps_step(frame, seconds(pending_dt_ns_));
  report_.estimator_wall_ns = clock ? clock->now_ns() - before_ns : 0;
  pending_dt_ns_ = 0;
  report_.estimator_updated = true;
  ++heartbeats_[slot(Health::kEstimator)];
  // The estimate flags a gated fix per frame: the antenna whose fix was offered and whose
  // accepted-fix age did not restart is the one that jumped.
  const auto& estimate = stack_->estimator_estimate();
  const double fix_age_s[2] = {estimate.tractor_fix_age_s, estimate.trailer_fix_age_s};
  for (std::size_t b = 0; b < 2; ++b) {
    const bool offered = b == 0 ? frame.tractor.has_value() : frame.trailer.has_value();
    jump_rejected_[b] = jump_rejected_[b] || (estimate.gps_outlier_rejected && offered && !(fix_age_s[b] < 1e-9));
  }
}

void VehicleLoop::try_start(std::int64_t now_ns) noexcept {
  const auto& tractor = gps_.fix(vehicle_io::Antenna::kTractor);
  const auto& trailer = gps_.fix(vehicle_io::Antenna::kTrailer);
  const auto beta = sensors_.measurement(MeasuredSignal::kHitchAngle, now_ns);
  if (!tractor.has_fix || !trailer.has_fix || !beta.valid) return;
  control_stack::GpsFrame frame;
  frame.tractor = nmhe::PlanarFix{tractor.east_m, tractor.north_m};
  frame.trailer = nmhe::PlanarFix{trailer.east_m, trailer.north_m};
  control_stack::SensorChannels sample;
  sample.hitch_angle_rad = beta.value;
  const auto dt = sensors_.measurement(MeasuredSignal::kTractorSteering, now_ns);
  const auto di = sensors_.measurement(MeasuredSignal::kTrailerSteering, now_ns);
  const auto v = sensors_.measurement(MeasuredSignal::kSpeed, now_ns);
  if (dt.valid) sample.delta_t_rad = dt.value;
  if (di.valid) sample.delta_i_rad = di.value;
  if (v.valid) sample.speed_mps = v.value;
  started_ = stack_->start(frame, sample) != nmhe::NmheStatus::kInitializing;
  if (!started_) return;
  fixes_seen_ = {tractor.fixes, trailer.fixes};
  last_estimator_ns_ = now_ns;
  pending_dt_ns_ = 0;
}

void VehicleLoop::control_step(std::int64_t now_ns) noexcept {
  (void)now_ns;
  report_.control_ran = true;
  if (!started_ || crashed(LoopComponent::kReference)) return;
  ++heartbeats_[slot(Health::kReference)];
  const auto& set = stack_->controllers();
  bool any_crashed = false;
  bool any_missed = false;
  for (int i = 0; i < set.component_count(); ++i) {
    const LoopComponent c = solver_component(set.component_name(i));
    const double ms = extra_ms(c);
    any_crashed = any_crashed || crashed(c);
    report_.simulated_solve_ms = std::max(report_.simulated_solve_ms, ms);
    report_.missed_deadline[static_cast<std::size_t>(c)] = ms > config_.solver_deadline_ms;
    any_missed = any_missed || ms > config_.solver_deadline_ms;
  }
  if (any_crashed) {
    report_.missed_deadline = {};
    return;  // a crashed solver publishes nothing: the loops keep the last references
  }
  ++heartbeats_[slot(Health::kController)];
  report_.control = any_missed ? stack_->control_step_overrun(config_.timing_clock)
                               : stack_->control_step(config_.timing_clock);
  report_.solved = report_.control.source != control_stack::SteeringSource::kExternal;
  if (!report_.solved) report_.missed_deadline = {};
  for (int i = 0; report_.solved && i < set.component_count(); ++i) {
    const LoopComponent c = solver_component(set.component_name(i));
    auto& solver = solvers_[static_cast<std::size_t>(solver_slot(c))];
    solver.present = true;
    ++solver.heartbeat;
    solver.status = report_.control.steering.status;
    solver.overrun = report_.missed_deadline[static_cast<std::size_t>(c)];
    solver.solve_time_s = extra_ms(c) * 1e-3;
  }
  if (report_.control.tractor_progress_m >= path_->length_m() - braking_distance_m_) path_complete_ = true;
}

void VehicleLoop::fill_inputs(std::int64_t now_ns) noexcept {
  auto& in = inputs_;
  for (std::size_t b = 0; b < 2; ++b) {
    const auto& fix = gps_.fix(static_cast<vehicle_io::Antenna>(b));
    in.gps[b].has_fix = fix.has_fix;
    in.gps[b].fix_age_s = fix.fix_age_s(now_ns);
    in.gps[b].quality = fix.quality;
    in.gps[b].jump_rejected = jump_rejected_[b];
  }
  jump_rejected_ = {false, false};
  if (started_) {
    in.estimator = supervisor::to_estimator_input(stack_->estimator_estimate(), heartbeats_[slot(Health::kEstimator)]);
    const auto& pose = stack_->estimate().pose;
    in.tracking_error_m[0] = path_->closest(pose(0), pose(1)).distance_m;
    in.tracking_error_m[1] = path_->closest(pose(3), pose(4)).distance_m;
  }
  in.solvers = solvers_;
  // What goes to the ECUs: the NMPC's steering references are their PI loops' references.
  in.commands.tractor_steering_rad = stack_->steering_references().tractor_rad;
  in.commands.trailer_steering_rad = stack_->steering_references().trailer_rad;
  in.commands.speed_setpoint_mps = config_.planned_speed_mps;
  for (std::size_t i = 0; i < heartbeats_.size(); ++i) {
    auto& h = in.components[i];
    h.present = true;
    h.health.state = rt::LifecycleState::active;
    h.health.steps = heartbeats_[i];
  }
  const auto& receivers = sensors_.receivers();
  in.can.present = true;
  in.can.bus_off = sensors_.bus_state() == can::CanBusState::kBusOff;
  in.can.error_passive = sensors_.bus_state() == can::CanBusState::kErrorPassive;
  in.can.link_down = !sensors_.link_status().link_up;
  in.can.refused_send_streak = actuators_.refused_send_streak();
  for (std::size_t s = 0; s < vehicle_io::kMeasuredSignalCount; ++s) {
    const auto* r = receivers.find(can_ids_[s]);
    auto& message = in.can.messages[s];
    message.present = r != nullptr;
    if (r == nullptr) continue;
    message.age_s = r->has_value() ? seconds(r->age_ns(now_ns)) : supervisor::kNever;
    message.checksum_failures = r->faults().bad_checksum;
    message.counter_failures = r->faults().counter_repeat + r->faults().counter_skip;
  }
  // The ECUs' own reports: ActuatorState in the steering feedback, NodeState in the heartbeats.
  for (std::size_t a = 0; a < supervisor::kActuators; ++a) {
    auto& actuator = in.actuators[a];
    const double node_state = latest(receivers, heartbeat_ids_[a], "NodeState");
    actuator.present = true;
    if (a < 2) {
      const auto m = sensors_.measurement(static_cast<MeasuredSignal>(a), now_ns);
      const double state = latest(receivers, can_ids_[a], "ActuatorState");
      actuator.node_reports_fault = node_state == 3.0 || state == 0.0;
      actuator.holding = state == 3.0;
      actuator.age_s = m.age_s;
    } else {
      const auto* r = receivers.find(heartbeat_ids_[a]);
      actuator.node_reports_fault = node_state == 3.0;
      actuator.holding = node_state == 2.0;
      actuator.age_s = r && r->has_value() ? seconds(r->age_ns(now_ns)) : supervisor::kNever;
    }
  }
  // Engaged from the first tick (hil-interface.md: "engaged at t = 0"); the commands stay
  // disabled until the stack has started. The nominal mode goes with that first engage only:
  // on later ticks kIdle keeps the supervisor's, so an operator's mode request stands.
  in.operator_input = pending_request_;
  pending_request_ = {};
  if (!engaged_) {
    in.operator_input.engage = true;
    if (in.operator_input.nominal_mode == supervisor::Mode::kIdle) {
      in.operator_input.nominal_mode = config_.supervisor.nominal_mode;
    }
  }
  in.operator_input.path_complete = path_complete_;
  engaged_ = true;
}

void merge_request(supervisor::OperatorInput& pending, const supervisor::OperatorInput& later) noexcept {
  pending.engage = pending.engage || later.engage;
  pending.resume = pending.resume || later.resume;
  pending.acknowledge = pending.acknowledge || later.acknowledge;
  pending.stop = pending.stop || later.stop;
  if (later.nominal_mode != supervisor::Mode::kIdle) pending.nominal_mode = later.nominal_mode;
}

void VehicleLoop::request(const supervisor::OperatorInput& operator_request) noexcept {
  merge_request(pending_request_, operator_request);
}

void VehicleLoop::apply(const supervisor::SupervisorOutput& out) noexcept {
  using supervisor::ControllerSet;
  switch (out.controllers) {
    case ControllerSet::kCooperative:
    case ControllerSet::kCentralized:
    case ControllerSet::kDecentralized:
      if (stack_->references_held()) stack_->release_references();
      stack_->select(set_of(out.controllers));
      speed_setpoint_mps_ = std::min(config_.planned_speed_mps, out.speed_limit_mps);
      break;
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

void VehicleLoop::supervise_and_actuate(std::int64_t now_ns) noexcept {
  fill_inputs(now_ns);
  output_ = supervisor_->step(inputs_, seconds(now_ns));
  apply(output_);
  vehicle_io::ActuatorCommands sent;
  const bool tracking = supervisor::is_tracking(output_.mode);
  const auto& references = stack_->steering_references();
  sent.tractor_steer_rad = tracking ? output_.tractor_steering_cmd_rad : references.tractor_rad;
  sent.trailer_steer_rad = tracking ? output_.trailer_steering_cmd_rad : references.trailer_rad;
  // Feed-forward to the hydrostat: the valve opening that settles at the setpoint.
  sent.valve_percent = std::clamp(100.0 * speed_setpoint_mps_ / config_.speed_at_full_valve_mps, -100.0, 100.0);
  // Before the start and once stopped the nodes hold and brake.
  const bool stopped = output_.mode == supervisor::Mode::kStopped || output_.mode == supervisor::Mode::kIdle;
  sent.enable = started_ && !stopped;
  if (!sent.enable) sent.valve_percent = 0.0;
  report_.sent = sent;
  const auto state = output_.mode == supervisor::Mode::kSafeStop ? vehicle_io::ControllerNodeState::kDegraded
                     : started_                                   ? vehicle_io::ControllerNodeState::kOperational
                                                                  : vehicle_io::ControllerNodeState::kBooting;
  actuators_.step(now_ns, sent, state);
}

void VehicleLoop::tick(std::int64_t now_ns) noexcept {
  poll_inputs(now_ns);
  estimator_step(now_ns);
  if (ticks_++ % static_cast<std::uint64_t>(config_.control_every_ticks) == 0) control_step(now_ns);
  supervise_and_actuate(now_ns);
}

void VehicleLoop::tick_lockstep(std::int64_t now_ns, std::uint64_t tractor_lines, std::uint64_t trailer_lines) noexcept {
  poll_inputs_lockstep(now_ns, tractor_lines, trailer_lines);
  estimator_step(now_ns);
  if (ticks_++ % static_cast<std::uint64_t>(config_.control_every_ticks) == 0) control_step(now_ns);
  supervise_and_actuate(now_ns);
}

}  // namespace hitch::vehicle
