#include "supervisor/safe_stop_controller.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::supervisor {

SafeStopController::SafeStopController(const SafeStopConfig& config, const ConstraintMonitorConfig& bounds,
                                       const reference::Path* path)
    : config_(config), bounds_(bounds) {
  if (path != nullptr) path_.emplace(*path);
}

void SafeStopController::begin(double t_s, double speed_mps, bool estimate_valid, const SafeStopPose& pose) noexcept {
  active_ = true;
  emergency_ = !estimate_valid;
  ramp_start_t_s_ = t_s;
  ramp_start_speed_mps_ = std::isfinite(speed_mps) ? std::max(0.0, std::abs(speed_mps)) : 0.0;
  if (!emergency_ && path_.has_value()) path_hint_s_m_ = path_->closest(pose.x_m, pose.y_m).point.s_m;
}

double SafeStopController::pure_pursuit_steering_rad(const SafeStopPose& pose) noexcept {
  const reference::Path& path = *path_;
  // Track the closest point near the last one, so a path that comes back near itself (the
  // paper's field rows, 20 m apart) cannot make the stop jump to another pass.
  const reference::ClosestPoint closest = path.closest_near(pose.x_m, pose.y_m, path_hint_s_m_, 5.0);
  path_hint_s_m_ = closest.point.s_m;
  const double lookahead_m = std::max(config_.min_lookahead_m, config_.lookahead_m);
  const double target_s_m = closest.point.s_m + lookahead_m;
  double target_x_m = 0.0;
  double target_y_m = 0.0;
  if (target_s_m <= path.length_m()) {
    const reference::PathPoint target = path.at(target_s_m);
    target_x_m = target.x_m;
    target_y_m = target.y_m;
  } else {
    // Past the end: continue straight along the end's heading (a stop at the path's end).
    const reference::PathPoint end = path.at(path.length_m());
    const double beyond_m = target_s_m - path.length_m();
    target_x_m = end.x_m + beyond_m * std::cos(end.heading_rad);
    target_y_m = end.y_m + beyond_m * std::sin(end.heading_rad);
  }
  // Pure pursuit (Coulter 1992) from the rear axle: curvature 2 sin(alpha) / L_d, steering
  // atan(L_t * curvature) for the tricycle of paper eq. (1) without slip.
  const double dx = target_x_m - pose.x_m;
  const double dy = target_y_m - pose.y_m;
  const double distance_m = std::max(std::hypot(dx, dy), 1e-6);
  const double alpha_rad = std::atan2(dy, dx) - pose.yaw_rad;
  const double bound_rad = bounds_.command_limit_rad(0);
  // A target behind the vehicle makes sin(alpha) small: turn towards it at full lock instead.
  if (std::cos(alpha_rad) < 0.0) return std::sin(alpha_rad) < 0.0 ? -bound_rad : bound_rad;
  const double curvature_1pm = 2.0 * std::sin(alpha_rad) / distance_m;
  const double steering_rad = std::atan(config_.tractor_wheelbase_m * curvature_1pm);
  return std::clamp(steering_rad, -bound_rad, bound_rad);
}

SafeStopCommand SafeStopController::step(double t_s, double measured_speed_mps, bool estimate_valid,
                                         const SafeStopPose& pose) noexcept {
  SafeStopCommand cmd;
  if (!active_) return cmd;
  const bool pose_finite = std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.yaw_rad);
  if (!emergency_ && (!estimate_valid || !pose_finite)) {
    // Continue the ramp from where it is, at the emergency rate.
    const double now_mps = std::max(0.0, ramp_start_speed_mps_ - config_.decel_mps2 * (t_s - ramp_start_t_s_));
    emergency_ = true;
    ramp_start_t_s_ = t_s;
    ramp_start_speed_mps_ = now_mps;
  }
  const double rate_mps2 = emergency_ ? config_.emergency_decel_mps2 : config_.decel_mps2;
  const double elapsed_s = std::max(0.0, t_s - ramp_start_t_s_);
  cmd.speed_setpoint_mps = std::max(0.0, ramp_start_speed_mps_ - rate_mps2 * elapsed_s);
  cmd.emergency = emergency_;
  cmd.tractor_steering_rad = emergency_ || !path_.has_value() ? 0.0 : pure_pursuit_steering_rad(pose);
  cmd.trailer_steering_rad = 0.0;
  // A non-finite measured speed cannot confirm standstill: the ramp's end then does.
  const bool slow = std::isfinite(measured_speed_mps) ? std::abs(measured_speed_mps) < config_.standstill_mps : true;
  cmd.standstill = cmd.speed_setpoint_mps <= 0.0 && slow;
  return cmd;
}

}  // namespace hitch::supervisor
