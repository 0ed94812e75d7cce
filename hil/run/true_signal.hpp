#pragma once
// The true value of what each sensor measures: the judge's reference for when a stuck sensor
// began to matter, and the value the injector records at its onset. The hitch-angle
// potentiometer sits at RJ1 and measures beta, the tractor's heading minus the drawbar's
// (hil/plant/tractor_trailer_plant.hpp). The trailer's heading is psi = theta - beta + delta_i
// (delta_i at RJ2), so beta = theta - psi + delta_i; theta - psi alone (eq. 1's hitch angle)
// differs from the reading by the trailer steering angle.
#include <cmath>
#include <numbers>

#include "hil/plant/paper_plant.hpp"
#include "hil/scenario/fault_spec.hpp"

namespace hitch::hil {

inline double true_hitch_angle_at_rj1_rad(const PlantState& truth) noexcept {
  return std::remainder(truth.pose(2) - truth.pose(5) + truth.delta_i_rad, 2.0 * std::numbers::pi);
}

inline double true_sensor_value(SensorSignal sensor, const PlantState& truth) noexcept {
  switch (sensor) {
    case SensorSignal::kHitchAngle: return true_hitch_angle_at_rj1_rad(truth);
    case SensorSignal::kTractorSteering: return truth.delta_t_rad;
    case SensorSignal::kTrailerSteering: return truth.delta_i_rad;
    case SensorSignal::kSpeed: return truth.speed_mps;
  }
  return 0.0;
}

}  // namespace hitch::hil
