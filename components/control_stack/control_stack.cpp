#include "components/control_stack/control_stack.hpp"

#include <cmath>

namespace hitch::control_stack {
namespace {

double wrap_angle(double a) noexcept { return std::remainder(a, 2.0 * 3.14159265358979323846); }

// PI steering loop on an actuator that follows its position command with a 0.1 s lag:
// ki = kp / lag cancels the actuator's pole (as in components/lowlevel's tests), so the loop
// settles with a time constant of lag / kp = 0.05 s, well inside the 0.2 s control sample.
lowlevel::SteeringLoopConfig steering_loop(double limit_rad, double sample_s) {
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

reference::ReferenceConfig reference_config(const ControlStackConfig& c) {
  reference::ReferenceConfig r;
  r.mode = c.reference_mode;
  r.tractor_wheelbase_m = c.nmpc.geometry.tractor_wheelbase_m;
  r.node_dt_s = c.nmpc.interval_s;
  r.horizon = c.nmpc.intervals;
  return r;
}

}  // namespace

std::unique_ptr<ControlStack> ControlStack::create(const reference::Path& path, const ControlStackConfig& config,
                                                   std::string& error) {
  if (!(config.planned_speed_mps > 0.0) || !(config.lowlevel_sample_s > 0.0) || !(config.speed_filter_s > 0.0)) {
    error = "planned speed, low-level sample time and speed filter must be positive";
    return nullptr;
  }
  auto controllers = ControllerSet::create(config.controller, config.nmpc, error);
  if (!controllers) return nullptr;
  try {
    return std::unique_ptr<ControlStack>(new ControlStack(path, config, std::move(controllers)));
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return nullptr;
  }
}

ControlStack::ControlStack(const reference::Path& path, const ControlStackConfig& config,
                           std::unique_ptr<ControllerSet> controllers)
    : path_(path),
      config_(config),
      controllers_(std::move(controllers)),
      estimator_(config.estimator),
      reference_(path, reference_config(config)),
      tractor_loop_(steering_loop(config.nmpc.tractor_steer_limit_rad, config.lowlevel_sample_s)),
      trailer_loop_(steering_loop(config.nmpc.trailer_steer_limit_rad, config.lowlevel_sample_s)),
      tractor_nodes_(static_cast<std::size_t>(config.nmpc.intervals) + 1),
      trailer_nodes_(static_cast<std::size_t>(config.nmpc.intervals) + 1) {}

EkfStatus ControlStack::start(const GpsPositions& fix, const SensorSample& sample) noexcept {
  const auto closest = path_.closest(fix.tractor_x_m, fix.tractor_y_m);
  const double tractor_yaw = closest.point.heading_rad;
  const auto status = estimator_.initialise(fix, tractor_yaw, tractor_yaw - sample.hitch_angle_rad);
  if (status != EkfStatus::kOk) return status;
  last_sample_ = sample;
  filtered_speed_mps_ = sample.speed_mps;
  sum_since_fix_ = {};
  samples_since_fix_ = 0;
  reference_.reset();
  tractor_loop_.reset(sample.delta_t_rad);
  trailer_loop_.reset(sample.delta_i_rad);
  references_ = {sample.delta_t_rad, sample.delta_i_rad, ocp::SolveStatus::kSuccess};
  load_nodes();
  controllers_->set_measured_steering({sample.delta_t_rad, sample.delta_i_rad});
  controllers_->reset(estimator_.estimate().pose);
  return status;
}

SteeringCommands ControlStack::sense_step(const SensorSample& sample) noexcept {
  const bool finite = std::isfinite(sample.delta_t_rad + sample.delta_i_rad + sample.hitch_angle_rad + sample.speed_mps);
  if (finite) {
    last_sample_ = sample;
    sum_since_fix_.delta_t_rad += sample.delta_t_rad;
    sum_since_fix_.delta_i_rad += sample.delta_i_rad;
    sum_since_fix_.hitch_angle_rad += sample.hitch_angle_rad;
    sum_since_fix_.speed_mps += sample.speed_mps;
    ++samples_since_fix_;
    const double a = 1.0 - std::exp(-config_.lowlevel_sample_s / config_.speed_filter_s);
    filtered_speed_mps_ += a * (sample.speed_mps - filtered_speed_mps_);
  }
  SteeringCommands out;
  out.delta_t_rad = tractor_loop_.step(references_.tractor_rad, sample.delta_t_rad).command;
  out.delta_i_rad = trailer_loop_.step(references_.trailer_rad, sample.delta_i_rad).command;
  return out;
}

EkfStatus ControlStack::gps_step(const GpsPositions& fix, double dt_s) noexcept {
  EkfInputs inputs;
  if (samples_since_fix_ > 0) {
    const double n = samples_since_fix_;
    inputs = {sum_since_fix_.delta_t_rad / n, sum_since_fix_.delta_i_rad / n, sum_since_fix_.speed_mps / n,
              sum_since_fix_.hitch_angle_rad / n};
  } else {
    inputs = {last_sample_.delta_t_rad, last_sample_.delta_i_rad, last_sample_.speed_mps, last_sample_.hitch_angle_rad};
  }
  sum_since_fix_ = {};
  samples_since_fix_ = 0;
  return estimator_.update(inputs, fix, dt_s);
}

void ControlStack::load_nodes() noexcept {
  const auto& x = estimator_.estimate();
  reference::TrackedPoses poses;
  poses.tractor = {x.pose(0), x.pose(1)};
  poses.tractor_heading_rad = x.pose(2);
  poses.trailer = {x.pose(3), x.pose(4)};
  if (reference_.update(poses, config_.planned_speed_mps, tractor_nodes_, trailer_nodes_) !=
      reference::ReferenceStatus::kOk) {
    return;
  }
  // The NMPC predicts with the estimated slips, the filtered wheel speed and the estimated hitch
  // angle, held over the horizon (eq. 1 takes v and beta as measured exogenous signals).
  nmpc::NodeSignals signals;
  signals.speed_mps = std::max(filtered_speed_mps_, 0.0);
  signals.hitch_angle_rad = x.pose(2) - x.pose(5);
  signals.longitudinal_slip = x.mu;
  signals.tractor_side_slip = x.kappa;
  signals.trailer_side_slip = x.eta;
  for (int k = 0; k <= controllers_->horizon(); ++k) {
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
    controllers_->set_node(k, r, signals);
  }
  tractor_progress_m_ = reference_.tractor_closest().point.s_m;
}

ControlSample ControlStack::control_step(const ocp::SolverClock* timing_clock) noexcept {
  ControlSample out;
  load_nodes();
  controllers_->set_measured_steering({last_sample_.delta_t_rad, last_sample_.delta_i_rad});
  const auto refs = controllers_->step(estimator_.estimate().pose, timing_clock);
  if (std::isfinite(refs.tractor_rad) && std::isfinite(refs.trailer_rad)) {
    references_ = refs;
  } else {
    references_.status = refs.status;
  }
  out.steering = references_;
  out.tractor_progress_m = tractor_progress_m_;
  return out;
}

}  // namespace hitch::control_stack
