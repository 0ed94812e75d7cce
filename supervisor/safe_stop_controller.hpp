#pragma once
// The safe-stop controller: it does not use the NMPC solvers. Pure pursuit from the estimated
// tractor rear-axle pose to a point `lookahead_m` ahead on the path, and a speed setpoint that
// ramps down at decel_mps2 from the speed at the request. When the estimate is invalid it
// steers straight and ramps down at emergency_decel_mps2 (issue 6, item 4).
// Sized at construction (a copy of the path); begin() and step() never allocate.
#include <optional>

#include "components/reference/path.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::supervisor {

struct SafeStopPose {
  double x_m = 0.0;  // tractor rear-axle centre (the antenna), local east-north frame
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct SafeStopCommand {
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;  // held straight: the trailer follows the tractor
  double speed_setpoint_mps = 0.0;
  bool emergency = false;    // steering straight at the emergency rate
  bool standstill = false;   // setpoint zero and measured speed under standstill_mps
};

class SafeStopController {
 public:
  // path may be null: the stop is then straight ahead, at decel_mps2.
  SafeStopController(const SafeStopConfig& config, const ConstraintMonitorConfig& bounds,
                     const reference::Path* path);

  // Starts a stop at t_s from speed_mps (the measured speed, or the setpoint if not finite).
  void begin(double t_s, double speed_mps, bool estimate_valid, const SafeStopPose& pose) noexcept;
  // pose is used only when estimate_valid; once the estimate is invalid the stop stays an
  // emergency stop (a flapping estimate must not make the steering flap).
  SafeStopCommand step(double t_s, double measured_speed_mps, bool estimate_valid,
                       const SafeStopPose& pose) noexcept;

  bool active() const noexcept { return active_; }
  void end() noexcept { active_ = false; }

 private:
  double pure_pursuit_steering_rad(const SafeStopPose& pose) noexcept;

  SafeStopConfig config_;
  ConstraintMonitorConfig bounds_;
  std::optional<reference::Path> path_;
  bool active_ = false;
  bool emergency_ = false;
  double ramp_start_t_s_ = 0.0;
  double ramp_start_speed_mps_ = 0.0;
  double path_hint_s_m_ = 0.0;
};

}  // namespace hitch::supervisor
