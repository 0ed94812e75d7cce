#pragma once
// The safe stop's speed profile as the supervisor publishes it in its output: the setpoint of
// the ramp, whether the stop is an emergency, standstill, and the steering held in STOPPED.
// supervisor/stop_ramp.hpp computes it.
namespace hitch::supervisor {

struct SafeStopProfile {
  double speed_setpoint_mps = 0.0;
  bool emergency = false;   // the emergency rate; the safe-stop controller steers straight
  bool standstill = false;  // setpoint zero and measured speed under standstill_mps
  // STOPPED: the steering held where the last command left it.
  double held_tractor_steering_rad = 0.0;
  double held_trailer_steering_rad = 0.0;
};

}  // namespace hitch::supervisor
