#include "supervisor/stop_ramp.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::supervisor {

void StopRamp::begin(double t_s, double speed_mps, bool estimate_valid) noexcept {
  active_ = true;
  emergency_ = !estimate_valid;
  ramp_start_t_s_ = t_s;
  ramp_start_speed_mps_ = std::isfinite(speed_mps) ? std::max(0.0, std::abs(speed_mps)) : 0.0;
}

SafeStopProfile StopRamp::step(double t_s, double measured_speed_mps, bool estimate_valid, bool pose_finite) noexcept {
  SafeStopProfile profile;
  if (!active_) return profile;
  if (!emergency_ && (!estimate_valid || !pose_finite)) {
    // Continue the ramp from where it is, at the emergency rate.
    const double now_mps = std::max(0.0, ramp_start_speed_mps_ - config_.decel_mps2 * (t_s - ramp_start_t_s_));
    emergency_ = true;
    ramp_start_t_s_ = t_s;
    ramp_start_speed_mps_ = now_mps;
  }
  const double rate_mps2 = emergency_ ? config_.emergency_decel_mps2 : config_.decel_mps2;
  const double elapsed_s = std::max(0.0, t_s - ramp_start_t_s_);
  profile.speed_setpoint_mps = std::max(0.0, ramp_start_speed_mps_ - rate_mps2 * elapsed_s);
  profile.emergency = emergency_;
  // A non-finite measured speed cannot confirm standstill: the ramp's end then does.
  const bool slow = std::isfinite(measured_speed_mps) ? std::abs(measured_speed_mps) < config_.standstill_mps : true;
  profile.standstill = profile.speed_setpoint_mps <= 0.0 && slow;
  return profile;
}

}  // namespace hitch::supervisor
