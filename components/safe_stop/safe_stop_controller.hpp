#pragma once
// The safe-stop controller's steering: it does not use the NMPC solvers. Pure pursuit from the
// estimated tractor rear-axle pose to a point `lookahead_m` ahead on the path, the trailer held
// straight (it follows the tractor); straight ahead in an emergency stop (the supervisor's
// StopRamp says when: the estimate is invalid). The speed setpoint is the supervisor's ramp.
// Sized at construction (a copy of the path); begin() and step() never allocate.
#include <optional>

#include "contracts/path/path.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::safe_stop {

struct SafeStopPose {
  double x_m = 0.0;  // tractor rear-axle centre (the antenna), local east-north frame
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct SafeStopSteering {
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;  // held straight: the trailer follows the tractor
};

class SafeStopController {
 public:
  // path may be null: the stop is then straight ahead.
  SafeStopController(const supervisor::SafeStopConfig& config, const supervisor::ConstraintMonitorConfig& bounds,
                     const reference::Path* path);

  // Starts a stop from pose (used only when the stop is not an emergency).
  void begin(bool emergency, const SafeStopPose& pose) noexcept;
  // pose is used only when the stop is not an emergency.
  SafeStopSteering step(bool emergency, const SafeStopPose& pose) noexcept;

 private:
  double pure_pursuit_steering_rad(const SafeStopPose& pose) noexcept;

  supervisor::SafeStopConfig config_;
  supervisor::ConstraintMonitorConfig bounds_;
  std::optional<reference::Path> path_;
  double path_hint_s_m_ = 0.0;
};

}  // namespace hitch::safe_stop
