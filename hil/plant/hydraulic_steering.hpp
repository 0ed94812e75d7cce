#pragma once
// One hydraulic steering axis as the actuator ECU drives it: a PI loop on the angle error
// commands the proportional valve; commands inside the valve's dead band move nothing; the
// cylinder's flow limits the rate and the rate lags the valve (first order); the mechanical
// stops limit the angle. A stuck actuator (fault) keeps its angle whatever it is told.
#include "hil/plant/rich_plant_config.hpp"

namespace hitch::hil {

class HydraulicSteering {
 public:
  explicit HydraulicSteering(const HydraulicSteeringConfig& config, double angle_rad = 0.0) noexcept
      : config_(config), angle_rad_(angle_rad) {}

  // One step of step_s towards reference_rad (clamped to the stops; non-finite: hold).
  void step(double reference_rad, double step_s) noexcept;

  void set_stuck(bool stuck) noexcept { stuck_ = stuck; }
  bool stuck() const noexcept { return stuck_; }
  double angle_rad() const noexcept { return angle_rad_; }
  double rate_rad_per_s() const noexcept { return rate_rad_per_s_; }

 private:
  HydraulicSteeringConfig config_;
  double angle_rad_ = 0.0;
  double rate_rad_per_s_ = 0.0;
  double integrator_rad_per_s_ = 0.0;
  bool stuck_ = false;
};

}  // namespace hitch::hil
