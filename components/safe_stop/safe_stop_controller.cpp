#include "components/safe_stop/safe_stop_controller.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::safe_stop {

SafeStopController::SafeStopController(const supervisor::SafeStopConfig& config,
                                       const supervisor::ConstraintMonitorConfig& bounds, const reference::Path* path)
    : config_(config), bounds_(bounds) {
  if (path != nullptr) path_.emplace(*path);
}

void SafeStopController::begin(bool emergency, const SafeStopPose& pose) noexcept {
  if (!emergency && path_.has_value()) path_hint_s_m_ = path_->closest(pose.x_m, pose.y_m).point.s_m;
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

SafeStopSteering SafeStopController::step(bool emergency, const SafeStopPose& pose) noexcept {
  SafeStopSteering steering;
  steering.tractor_steering_rad = emergency || !path_.has_value() ? 0.0 : pure_pursuit_steering_rad(pose);
  steering.trailer_steering_rad = 0.0;
  return steering;
}

}  // namespace hitch::safe_stop
