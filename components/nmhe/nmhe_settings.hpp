#pragma once
// Configuration of the moving-horizon estimator. Defaults: the paper's sensor standard
// deviations (section 4.2) and slip bounds (eq. 12); the horizon and the noise densities are
// hitch's choices, justified in sdd.md.
#include <numbers>
#include <string>

namespace hitch::nmhe {

struct NmheSettings {
  // Window: one node per GPS period (20 Hz), 10 intervals = 0.5 s.
  int horizon = 10;
  double interval_s = 0.05;
  int integrator_substeps = 1;

  // Measurement standard deviations (paper section 4.2).
  double gps_std_m = 0.03;
  double tractor_steering_std_rad = 0.0175;
  double trailer_steering_std_rad = 0.0175;
  // A node without a steering sample keeps the last one as a weak reference, so the input
  // is regularised instead of free.
  double held_steering_std_rad = 0.35;

  // Random-walk densities of the arrival-cost covariance (per sqrt(second)): the kinematic
  // model's error (speed noise, wheel slip changes) and the slow change of the slips.
  double position_process_std_m = 0.05;
  double yaw_process_std_rad = 0.02;
  double slip_process_std = 0.01;

  // Start: positions from the first fixes, both yaws from the trailer-to-tractor vector.
  double initial_yaw_std_rad = 0.5;
  double initial_slip = 0.9;
  double initial_slip_std = 0.2;

  // Slip bounds (paper eq. 12), held by the logit map of nmhe_model.hpp. The random walk of a
  // logit is capped, as near a bound a small slip change is a large logit change.
  double slip_min = 0.25;
  double slip_max = 1.0;
  double max_logit_process_std = 0.5;
  // The window's slip logits are held within +-this (4.6: the slips 1 % of their range inside
  // the bounds, where a logit's slip derivative is still 0.01). Further out the measurements
  // cannot move a logit back: a slip driven to its bound by an effect eq. (1) has not got (on
  // a cross slope the tractor crabs with its wheels turned uphill, and kappa went to 0.250)
  // would stay there where it is observable again, and the controllers steered the next curve
  // with a quarter of the true kappa into a jackknife.
  double max_abs_slip_logit = 4.6;

  // The estimate leaves its bounds when the bodies drift apart or fold beyond what the
  // drawbar allows (antenna separation, |theta - psi|).
  double min_body_separation_m = 1.0;
  double max_body_separation_m = 4.5;
  double max_abs_yaw_difference_rad = 90.0 * std::numbers::pi / 180.0;

  // A fix is rejected as a jump when it is both this many standard deviations of the
  // predicted innovation and this far from the predicted position.
  double outlier_gate_sigma = 5.0;
  double outlier_min_jump_m = 0.5;

  // Physical ranges of the sensors; a value outside is rejected and counted.
  double max_abs_coordinate_m = 1e5;
  double min_speed_mps = -3.0;
  double max_speed_mps = 8.0;
  double max_abs_tractor_steering_rad = 40.0 * std::numbers::pi / 180.0;  // actuator limit 35 deg
  double max_abs_trailer_steering_rad = 30.0 * std::numbers::pi / 180.0;  // actuator limit 25 deg
  double max_abs_hitch_angle_rad = 80.0 * std::numbers::pi / 180.0;

  double dead_reckoning_after_s = 0.15;  // three missed GPS periods
  double kappa_excitation_rad = 0.05;     // |delta_t| needed to observe kappa (tan(kappa delta))

  // Not converging: the Gauss-Newton step's max-norm (metres, radians, logits) above this for
  // this many ticks in a row.
  double divergence_step = 1.0;
  int divergence_ticks = 10;

  int qp_max_iterations = 30;
  double qp_tolerance = 1e-7;
};

// An empty string if usable, else what is wrong (set-up time only).
std::string validate(const NmheSettings& settings);

}  // namespace hitch::nmhe
