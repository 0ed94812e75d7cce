#include "components/control_stack/control_stack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hitch::control_stack {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap_angle(double a) noexcept { return std::remainder(a, 2.0 * 3.14159265358979323846); }

}  // namespace

lowlevel::SteeringLoopConfig default_steering_loop(double limit_rad, double sample_s) {
  lowlevel::SteeringLoopConfig c;
  c.steering_min_rad = -limit_rad;
  c.steering_max_rad = limit_rad;
  c.pi.kp = 2.0;
  c.pi.ki_per_s = 2.0 / 0.1;
  c.pi.output_min = -limit_rad;
  c.pi.output_max = limit_rad;
  c.pi.output_rate_per_s = 1.0;
  c.pi.sample_time_s = sample_s;
  return c;
}

namespace {

reference::ReferenceConfig reference_config(const ControlStackConfig& c) {
  reference::ReferenceConfig r;
  r.mode = c.reference_mode;
  r.tractor_wheelbase_m = c.nmpc.geometry.tractor_wheelbase_m;
  r.node_dt_s = c.nmpc.interval_s;
  r.horizon = c.nmpc.intervals;
  return r;
}

bool finite(const SteeringReferences& r) noexcept { return std::isfinite(r.tractor_rad) && std::isfinite(r.trailer_rad); }

}  // namespace

nmhe::NmheSettings loop_estimator_settings() {
  nmhe::NmheSettings s;
  s.position_process_std_m = 0.01;
  s.yaw_process_std_rad = 0.005;
  s.slip_process_std = 0.02;
  return s;
}

lowlevel::SpeedCascadeConfig default_speed_cascade(double sample_s) {
  lowlevel::SpeedCascadeConfig config;
  config.speed.kp = 1.0;
  config.speed.ki_per_s = 1.0;
  config.speed.kd_s = 0.02;
  config.speed.derivative_filter_s = 0.05;
  config.speed.output_min = 0.0;
  config.speed.output_max = 1.0;
  config.speed.sample_time_s = sample_s;
  config.pedal.kp = 20.0;
  config.pedal.ki_per_s = 200.0;
  config.pedal.output_min = -10.0;
  config.pedal.output_max = 10.0;
  config.pedal.output_rate_per_s = 200.0;
  config.pedal.sample_time_s = sample_s;
  return config;
}

std::unique_ptr<ControlStack> ControlStack::create(const reference::Path& path, const ControlStackConfig& config,
                                                   std::string& error) {
  if (!(config.planned_speed_mps > 0.0) || !(config.lowlevel_sample_s > 0.0) || !(config.speed_filter_s > 0.0) ||
      !(config.min_planning_speed_mps >= 0.0) || !std::isfinite(config.min_planning_speed_mps)) {
    error = "planned speed, low-level sample time and speed filter must be positive, the minimum planning speed finite and not negative";
    return nullptr;
  }
  if (!(config.initial_slip > config.estimator.slip_min && config.initial_slip < config.estimator.slip_max) ||
      !(config.initial_slip_std > 0.0) || !(config.initial_yaw_std_rad > 0.0)) {
    error = "initial slip must lie strictly inside the slip bounds, its and the yaw's deviation positive";
    return nullptr;
  }
  Parts parts;
  for (auto kind : {ControllerSetKind::kCooperative, ControllerSetKind::kCentralized, ControllerSetKind::kDecentralized}) {
    parts.sets[index(kind)] = ControllerSet::create(kind, config.nmpc, error);
    if (!parts.sets[index(kind)]) return nullptr;
  }
  parts.tractor_loop = lowlevel::SteeringLoop::create(
      default_steering_loop(config.nmpc.tractor_steer_limit_rad, config.lowlevel_sample_s), error);
  if (!parts.tractor_loop) return nullptr;
  parts.trailer_loop = lowlevel::SteeringLoop::create(
      default_steering_loop(config.nmpc.trailer_steer_limit_rad, config.lowlevel_sample_s), error);
  if (!parts.trailer_loop) return nullptr;
  parts.speed_cascade =
      lowlevel::SpeedCascade::create(config.speed_cascade.value_or(default_speed_cascade(config.lowlevel_sample_s)), error);
  if (!parts.speed_cascade) return nullptr;
  parts.estimator = nmhe::MovingHorizonEstimator::create(config.estimator, config.nmpc.geometry, error);
  if (!parts.estimator) return nullptr;
  parts.reference = reference::TrackingReference::create(path, reference_config(config), error);
  if (!parts.reference) return nullptr;
  return std::unique_ptr<ControlStack>(new ControlStack(path, config, std::move(parts)));
}

ControlStack::ControlStack(const reference::Path& path, const ControlStackConfig& config, Parts parts)
    : path_(path),
      config_(config),
      sets_(std::move(parts.sets)),
      active_(config.controller),
      estimator_(std::move(parts.estimator)),
      window_(config.estimator),
      reference_(std::move(parts.reference)),
      tractor_loop_(std::move(parts.tractor_loop)),
      trailer_loop_(std::move(parts.trailer_loop)),
      speed_cascade_(std::move(parts.speed_cascade)),
      tractor_nodes_(static_cast<std::size_t>(config.nmpc.intervals) + 1),
      trailer_nodes_(static_cast<std::size_t>(config.nmpc.intervals) + 1),
      speed_setpoint_mps_(config.planned_speed_mps) {}

nmhe::NmheStatus ControlStack::start(const GpsFrame& fix, const SensorChannels& sample) noexcept {
  window_.clear();
  const SensorChannels accepted = window_.add(sample);
  window_.clear();
  if (!fix.tractor || !fix.trailer || !accepted.hitch_angle_rad || !std::isfinite(fix.tractor->x_m) ||
      !std::isfinite(fix.tractor->y_m)) {
    return nmhe::NmheStatus::kInitializing;
  }
  const auto closest = path_.closest(fix.tractor->x_m, fix.tractor->y_m);
  const double tractor_yaw = closest.point.heading_rad;
  // The trailer's yaw in the estimator's sense: its body heading for eq. (1), its track heading
  // chi = tractor yaw - beta + eta delta_i behind a drawbar.
  const double trailer_yaw = tractor_yaw - *accepted.hitch_angle_rad +
                             (drawbar() ? config_.initial_slip * accepted.delta_i_rad.value_or(0.0) : 0.0);
  nmhe::NmheVector state;
  state << fix.tractor->x_m, fix.tractor->y_m, tractor_yaw, fix.trailer->x_m, fix.trailer->y_m,
      trailer_yaw, config_.initial_slip, config_.initial_slip, config_.initial_slip;
  nmhe::NmheVector std_dev;
  const double g = config_.estimator.gps_std_m;
  const double y = config_.initial_yaw_std_rad;
  const double s = config_.initial_slip_std;
  std_dev << g, g, y, g, g, y, s, s, s;
  time_s_ = 0.0;
  nmhe::MeasurementFrame at_start;
  at_start.tractor_gps = fix.tractor;
  at_start.trailer_gps = fix.trailer;
  at_start.tractor_steering_rad = accepted.delta_t_rad;
  at_start.trailer_steering_rad = estimator_trailer_steering(accepted.delta_i_rad);
  at_start.hitch_angle_rad = accepted.hitch_angle_rad;
  at_start.speed_mps = accepted.speed_mps;
  if (!estimator_->initialize(state, std_dev, time_s_, at_start)) return nmhe::NmheStatus::kInitializing;
  started_ = true;
  publish_view();

  measured_steering_ = {accepted.delta_t_rad.value_or(0.0), accepted.delta_i_rad.value_or(0.0)};
  filtered_speed_mps_ = accepted.speed_mps.value_or(0.0);
  reference_->reset();
  tractor_loop_->reset(measured_steering_.tractor_rad);
  trailer_loop_->reset(measured_steering_.trailer_rad);
  speed_cascade_->reset(0.0, 0.0);
  references_ = {measured_steering_.tractor_rad, measured_steering_.trailer_rad, ocp::SolveStatus::kSuccess};
  held_ = false;
  load_nodes();
  active().set_measured_steering(measured_steering_);
  active().reset(view_.pose);
  return estimator_->estimate().status;
}

SteeringCommands ControlStack::sense_step(const SensorChannels& sample) noexcept {
  ++lowlevel_steps_;
  const SensorChannels accepted = window_.add(sample);
  if (accepted.delta_t_rad) measured_steering_.tractor_rad = *accepted.delta_t_rad;
  if (accepted.delta_i_rad) measured_steering_.trailer_rad = *accepted.delta_i_rad;
  if (accepted.speed_mps) {
    const double a = 1.0 - std::exp(-config_.lowlevel_sample_s / config_.speed_filter_s);
    filtered_speed_mps_ += a * (*accepted.speed_mps - filtered_speed_mps_);
  }
  // A missing or rejected measurement reaches each loop as NaN: the loop holds its command and
  // reports kNonFiniteInput rather than acting on a stale angle.
  SteeringCommands out;
  out.delta_t_rad = tractor_loop_->step(references_.tractor_rad, accepted.delta_t_rad.value_or(kNaN)).command;
  out.delta_i_rad = trailer_loop_->step(references_.trailer_rad, accepted.delta_i_rad.value_or(kNaN)).command;
  out.speed_setpoint_mps = speed_setpoint_mps_;
  const auto speed = speed_cascade_->step(speed_setpoint_mps_, accepted.speed_mps.value_or(kNaN),
                                         sample.pedal_position.value_or(kNaN));
  out.pedal_reference = speed.pedal_reference;
  out.valve_voltage_v = speed.valve_voltage_v;
  out.speed_status = speed.pedal_status != lowlevel::LoopStatus::kOk ? speed.pedal_status : speed.speed_status;
  return out;
}

nmhe::NmheStatus ControlStack::gps_step(const GpsFrame& fix, double dt_s) noexcept {
  if (!started_) return nmhe::NmheStatus::kInitializing;
  nmhe::MeasurementFrame frame;
  frame.tractor_gps = fix.tractor;
  frame.trailer_gps = fix.trailer;
  window_.drain_into(frame);
  frame.trailer_steering_rad = estimator_trailer_steering(frame.trailer_steering_rad);
  // A non-finite or non-positive dt gives a time the NMHE rejects (kRejectedFrame); the
  // stack's clock only moves with accepted ticks.
  const double time_s = time_s_ + dt_s;
  const auto& estimate = estimator_->update(frame, time_s);
  if (estimate.status != nmhe::NmheStatus::kRejectedFrame) time_s_ = time_s;
  ++estimator_ticks_;
  publish_view();
  return estimate.status;
}

void ControlStack::publish_view() noexcept {
  const auto& e = estimator_->estimate();
  if (e.status == nmhe::NmheStatus::kInitializing || !e.state.allFinite()) return;
  view_.pose = e.state.head<6>();
  view_.mu = e.state(nmhe::kLongitudinalSlip);
  view_.kappa = e.state(nmhe::kTractorSideSlip);
  view_.eta = e.state(nmhe::kTrailerSideSlip);
}

reference::ReferenceStatus ControlStack::load_nodes() noexcept {
  const auto& x = view_;
  reference::TrackedPoses poses;
  poses.tractor = {x.pose(0), x.pose(1)};
  poses.tractor_heading_rad = x.pose(2);
  poses.trailer = {x.pose(3), x.pose(4)};
  // The plan is spatial: node k is where the body gets at the ground speed the NMPC predicts
  // with (mu times the filtered wheel speed), and that speed is held at least at
  // min_planning_speed_mps. Spaced at the planned speed instead, the nodes ran ahead of a
  // slipping vehicle (mu 0.9: 2.4 cm per node, 36 cm at the horizon's end) and on the arcs the
  // NMPC cut towards the chord (3-7 cm inside the curves on the rich plant). Planned at a low
  // true speed, the horizon shrinks with it (1.3 m at 0.5 m/s, less than the wheelbase and the
  // trailer) and the loop oscillated. eq. (1) depends on distance, not time (every rate is
  // proportional to v), so planning at the higher speed gives the same path over a longer
  // preview, of which the vehicle drives less than one interval before the next sample
  // (sdd.md, "Where the curve error came from").
  const double planning_speed_mps = std::max(filtered_speed_mps_, config_.min_planning_speed_mps);
  const double reference_speed_mps = x.mu * planning_speed_mps;
  const auto status = reference_->update(poses, reference_speed_mps, tractor_nodes_, trailer_nodes_);
  if (status != reference::ReferenceStatus::kOk) return status;
  // The NMPC predicts with the estimated slips, the filtered wheel speed and the estimated hitch
  // angle, held over the horizon (eq. 1 takes v and beta as measured exogenous signals).
  nmpc::NodeSignals signals;
  signals.speed_mps = planning_speed_mps;
  signals.hitch_angle_rad = x.pose(2) - x.pose(5);
  signals.longitudinal_slip = x.mu;
  signals.tractor_side_slip = x.kappa;
  signals.trailer_side_slip = x.eta;
  ControllerSet& set = active();
  for (int k = 0; k <= set.horizon(); ++k) {
    const auto& t = tractor_nodes_[static_cast<std::size_t>(k)];
    const auto& i = trailer_nodes_[static_cast<std::size_t>(k)];
    nmpc::NodeReference r;
    r.tractor_x_m = t.x_m;
    r.tractor_y_m = t.y_m;
    // Path headings unwrapped next to the estimate, so the (tiny) yaw weight never sees 2 pi.
    r.tractor_yaw_rad = x.pose(2) + wrap_angle(t.heading_rad - x.pose(2));
    r.trailer_x_m = i.x_m;
    r.trailer_y_m = i.y_m;
    r.trailer_yaw_rad = x.pose(5) + wrap_angle(i.heading_rad - x.pose(5));
    set.set_node(k, r, signals);
  }
  tractor_progress_m_ = reference_->tractor_closest().point.s_m;
  return status;
}

ControlSample ControlStack::run_sample(const ocp::SolverClock* timing_clock, bool overrun) noexcept {
  ++control_samples_;
  ControlSample out;
  out.controller = active_;
  out.reference_status = load_nodes();
  out.tractor_progress_m = tractor_progress_m_;
  if (held_) {
    out.steering = references_;
    out.source = SteeringSource::kExternal;
    return out;
  }
  ControllerSet& set = active();
  const SteeringReferences shifted = set.shifted_plan();  // the previous sample's plan, before this solve
  set.set_measured_steering(measured_steering_);
  const SteeringReferences solved = set.step(view_.pose, timing_clock);
  const SteeringReferences& applied = overrun ? shifted : solved;
  if (finite(applied)) {
    references_ = applied;
  } else {
    references_.status = applied.status;
  }
  out.steering = references_;
  out.source = overrun ? SteeringSource::kShiftedPlan : SteeringSource::kSolve;
  return out;
}

ControlSample ControlStack::control_step(const ocp::SolverClock* timing_clock) noexcept {
  return run_sample(timing_clock, false);
}

ControlSample ControlStack::control_step_overrun(const ocp::SolverClock* timing_clock) noexcept {
  return run_sample(timing_clock, true);
}

ocp::SolveStatus ControlStack::select(ControllerSetKind kind) noexcept {
  if (kind == active_) return ocp::SolveStatus::kSuccess;
  active_ = kind;
  load_nodes();
  active().set_measured_steering(measured_steering_);
  return active().reset(view_.pose);
}

void ControlStack::hold_references(const SteeringReferences& references) noexcept {
  held_ = true;
  if (finite(references)) {
    references_ = references;
  } else {
    references_.status = ocp::SolveStatus::kNonFiniteInput;
  }
}

ocp::SolveStatus ControlStack::release_references() noexcept {
  if (!held_) return ocp::SolveStatus::kSuccess;
  held_ = false;
  load_nodes();
  active().set_measured_steering(measured_steering_);
  return active().reset(view_.pose);
}

Heartbeats ControlStack::heartbeats() const noexcept {
  Heartbeats h;
  h.lowlevel_steps = lowlevel_steps_;
  h.estimator_ticks = estimator_ticks_;
  h.control_samples = control_samples_;
  for (int i = 0; i < ControllerSet::kMaxComponents; ++i) h.solver_steps[i] = controllers().solve_count(i);
  return h;
}

}  // namespace hitch::control_stack
