#pragma once
// Cascade speed controller (paper section 4.1): the outer PID turns the speed error into a
// desired pedal position, the inner PID turns the pedal position error into the voltage of the
// hydrostat's electro-mechanical valve. Both loops run every step at one sample time. Outer
// anti-windup also sees the inner loop: while the valve voltage is clamped (saturation or rate)
// on the previous step, the outer loop does not integrate in the direction that clamp blocks.
#include "components/lowlevel/pid.hpp"

namespace hitch::lowlevel {

struct SpeedCascadeConfig {
  PidConfig speed;  // speed [m/s] -> pedal position (its output limits are the pedal's travel)
  PidConfig pedal;  // pedal position -> valve voltage [V] (its output limits are the valve's)
};

struct SpeedCascadeOutput {
  double pedal_reference = 0.0;
  double valve_voltage_v = 0.0;
  LoopStatus speed_status = LoopStatus::kOk;
  LoopStatus pedal_status = LoopStatus::kOk;
};

class SpeedCascade {
 public:
  // nullptr and `error` naming the setting (speed.<name>, pedal.<name>) when the two sample
  // times differ or a loop's configuration is invalid.
  static std::unique_ptr<SpeedCascade> create(const SpeedCascadeConfig& config, std::string& error);

  // Any non-finite input: both outputs held, both statuses kNonFiniteInput, state unchanged.
  SpeedCascadeOutput step(double speed_reference_mps, double speed_measured_mps, double pedal_measured) noexcept;
  void reset(double pedal_reference, double valve_voltage_v) noexcept;

  const Pid& speed_loop() const noexcept { return speed_; }
  const Pid& pedal_loop() const noexcept { return pedal_; }

 private:
  SpeedCascade(const Pid& speed, const Pid& pedal) : speed_(speed), pedal_(pedal) {}

  Pid speed_;
  Pid pedal_;
  int inner_blocked_direction_ = 0;
};

}  // namespace hitch::lowlevel
