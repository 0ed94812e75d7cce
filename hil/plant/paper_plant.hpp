#pragma once
// The HIL plant, v1: the paper's kinematic model (eq. 1) as the "true" vehicle, integrated with
// RK4 steps of 10 ms. What makes it a plant rather than the controllers' model:
//  - true slips (mu, kappa, eta) from the scenario, replaced inside slip patches chosen by the
//    distance the tractor has travelled (odometer, integral of mu v dt);
//  - steering actuators: a first-order lag (0.1 s) with a rate limit (40 deg/s) towards the
//    low-level loops' command, against the mechanical stops (+-35 deg tractor, +-25 deg trailer);
//  - speed: a first-order lag (0.5 s) towards the commanded speed, acceleration limited to
//    0.5 m/s^2 (the brake to standstill at the path's end uses that limit);
//  - the hitch angle is not a free signal: beta = theta - psi, the angle between the tractor's
//    and the trailer's yaw, evaluated at every RK4 stage from the state. This is the reading of
//    eq. (1) under which psi' is the yaw rate of a trailer hitched at RJ1 (the standard
//    off-axle-hitch trailer with the drawbar l): psi' = v/L_i (sin(beta) - l/L_t tan(delta) cos(beta))
//    for eta = kappa = 1 and delta_i = 0.
// As in eq. (1), the trailer's position is integrated from its own yaw and the tractor's speed;
// it is not re-projected onto the drawbar geometry (the controllers' model does the same).
#include <Eigen/Core>

#include "components/model/vehicle_parameters.hpp"
#include "hil/scenario/scenario.hpp"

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

  double hitch_angle_rad() const noexcept { return pose(2) - pose(5); }
};

struct ActuatorCommand {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double speed_mps = 0.0;
};

struct PlantConfig {
  model::VehicleGeometry geometry{};
  double step_s = 0.01;
  double steering_lag_s = 0.1;
  double steering_rate_rad_per_s = 40.0 * 3.14159265358979323846 / 180.0;
  double tractor_steering_stop_rad = 35.0 * 3.14159265358979323846 / 180.0;
  double trailer_steering_stop_rad = 25.0 * 3.14159265358979323846 / 180.0;
  double speed_lag_s = 0.5;
  double acceleration_limit_mps2 = 0.5;
};

class PaperPlant {
 public:
  PaperPlant(const PlantConfig& config, const PlantSpec& slips, const PlantState& initial);

  // Advances by whole plant steps over duration_s (a multiple of step_s) with the command held.
  void advance(const ActuatorCommand& command, double duration_s) noexcept;

  const PlantState& state() const noexcept { return state_; }
  const PlantConfig& config() const noexcept { return config_; }

 private:
  void step(const ActuatorCommand& command) noexcept;
  void update_slips() noexcept;
  Eigen::Matrix<double, 6, 1> flow(const Eigen::Matrix<double, 6, 1>& pose) const noexcept;

  PlantConfig config_;
  PlantSpec slips_;
  PlantState state_;
};

}  // namespace hitch::hil
