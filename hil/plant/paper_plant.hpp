#pragma once
// The plant's state in the controllers' terms (paper eq. 1): what the trace's true_ columns,
// the tracking statistics and the fault judge read. TractorTrailerPlant::paper_view() fills it
// from the rich plant: the pose at the tractor's rear-axle centre and the trailer's antenna
// point (its axle centre), the trailer's heading, the wheel speed, the actual steering angles,
// the odometer and the true slips, in eq. (1)'s terms (hence the name), which the judge
// (hil/run/fault_judge.hpp) reads.
#include <Eigen/Core>

namespace hitch::hil {

struct PlantState {
  Eigen::Matrix<double, 6, 1> pose = Eigen::Matrix<double, 6, 1>::Zero();  // x_t, y_t, theta, x_i, y_i, psi
  double speed_mps = 0.0;          // v, the wheel-encoder speed (ground speed is mu v)
  double delta_t_rad = 0.0;        // actual tractor steering angle
  double delta_i_rad = 0.0;        // actual trailer steering angle
  double odometer_m = 0.0;         // ground distance travelled by the tractor
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
  // The dynamic plant's lateral drawbar force on the tractor at RJ1, to its left [N]; zero on the
  // kinematic plant, which has no forces.
  double drawbar_lateral_n = 0.0;

  double hitch_angle_rad() const noexcept { return pose(2) - pose(5); }
};

struct ActuatorCommand {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double speed_mps = 0.0;
};


}  // namespace hitch::hil
