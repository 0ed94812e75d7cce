#pragma once
// What every monitor may know besides the inputs: the time, the mode before this tick's
// arbitration, and the supervisor's own view of the previous tick (the command in force,
// the speed limit, the filtered measurements).
#include "contracts/supervisor/mode.hpp"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::supervisor {

struct FilteredSignals {
  double speed_mps = 0.0;
  double hitch_angle_rad = 0.0;
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
};

struct AppliedCommand {
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
  double speed_setpoint_mps = 0.0;
};

struct MonitorContext {
  double t_s = 0.0;
  double dt_s = 0.0;            // since the previous tick (0 on the first)
  double start_s = 0.0;         // time of the first tick
  Mode mode = Mode::kIdle;      // before this tick's arbitration
  bool mode_changed = false;    // the previous tick changed the mode
  double speed_limit_mps = 0.0; // the previous tick's
  AppliedCommand applied;       // the previous tick's command in force
  FilteredSignals filtered;     // this tick's, low-passed
  // The speed the vehicle runs on: the filtered reading, or the estimated speed while a speed
  // sensor found stuck is ridden through (the previous tick's speed_from_estimate). The
  // limits and the stop judge it; the stuck-sensor tests keep judging the raw reading.
  double speed_in_use_mps = 0.0;
  bool estimate_valid = false;  // this tick's (EstimatorMonitor decides it first)
  // A needed CAN message is lost or the bus is off (CanMonitor decides it first): the drivers
  // then hold their last values, so a reading that does not move is no evidence of a stuck
  // sensor or actuator.
  bool measurements_held = false;
  double measurement_age_s = 0.0;  // the oldest needed CAN message's age (CanMonitor)
  bool engaged() const noexcept { return mode != Mode::kIdle; }
};

}  // namespace hitch::supervisor
