#pragma once
// The safe stop's speed profile, which the supervisor owns because its end is a mode decision:
// from the speed at the request the setpoint ramps down at decel_mps2, and once the estimate
// is invalid (or its pose not finite) at emergency_decel_mps2 from where it was, latched (a
// flapping estimate must not make the stop flap). Standstill, which ends SAFE_STOP, is the
// setpoint at zero with the measured speed under standstill_mps. The stop's steering is the
// safe-stop controller's (components/safe_stop), which steers straight in an emergency stop.
// Never allocates.
#include "contracts/supervisor/safe_stop_profile.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::supervisor {

class StopRamp {
 public:
  explicit StopRamp(const SafeStopConfig& config) noexcept : config_(config) {}

  // Starts a stop at t_s from speed_mps (the measured speed, or the setpoint if not finite).
  void begin(double t_s, double speed_mps, bool estimate_valid) noexcept;
  SafeStopProfile step(double t_s, double measured_speed_mps, bool estimate_valid, bool pose_finite) noexcept;

  bool active() const noexcept { return active_; }
  void end() noexcept { active_ = false; }

 private:
  SafeStopConfig config_;
  bool active_ = false;
  bool emergency_ = false;
  double ramp_start_t_s_ = 0.0;
  double ramp_start_speed_mps_ = 0.0;
};

}  // namespace hitch::supervisor
