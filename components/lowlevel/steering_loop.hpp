#pragma once
// PI steering loop of one body (paper section 4.1: "two low level controllers, PI controllers
// in our case, are used to control the steering mechanisms"): tracks the NMPC's steering
// reference with the measured angle (tractor potentiometer, trailer inductive sensor) and
// commands the steering actuator. The reference is first clamped to the body's steering bounds
// (tractor +-35 deg, trailer +-25 deg); saturation, rate limit and anti-windup are the Pid's.
#include <numbers>

#include "components/lowlevel/pid.hpp"

namespace hitch::lowlevel {

inline constexpr double kTractorSteeringLimitRad = 35.0 * std::numbers::pi / 180.0;
inline constexpr double kTrailerSteeringLimitRad = 25.0 * std::numbers::pi / 180.0;

struct SteeringLoopConfig {
  double steering_min_rad = -kTractorSteeringLimitRad;
  double steering_max_rad = kTractorSteeringLimitRad;
  PidConfig pi;  // kd_s must be 0: a PI loop
};

struct SteeringOutput {
  double command = 0.0;  // actuator command, in the units of pi.output_min/max
  LoopStatus status = LoopStatus::kOk;
  bool reference_clamped = false;  // the reference was outside the steering bounds
};

class SteeringLoop {
 public:
  // nullptr and `error` naming the setting on kd != 0, bounds not finite or min >= max, or an
  // invalid PI configuration (its settings as pi.<name>).
  static std::unique_ptr<SteeringLoop> create(const SteeringLoopConfig& config, std::string& error);

  SteeringOutput step(double reference_rad, double measured_rad) noexcept;
  void reset(double command) noexcept { pi_.reset(command); }
  const Pid& pi() const noexcept { return pi_; }

 private:
  SteeringLoop(const SteeringLoopConfig& config, const Pid& pi);

  double steering_min_rad_;
  double steering_max_rad_;
  Pid pi_;
};

}  // namespace hitch::lowlevel
