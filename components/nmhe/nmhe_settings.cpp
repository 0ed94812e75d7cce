#include "components/nmhe/nmhe_settings.hpp"

#include <cmath>

namespace hitch::nmhe {

namespace {
bool positive(double value) { return std::isfinite(value) && value > 0.0; }
}  // namespace

std::string validate(const NmheSettings& s) {
  if (s.horizon < 2) return "horizon must be at least two intervals (the arrival cost moves to x_1)";
  if (!positive(s.interval_s)) return "interval_s must be positive and finite";
  if (s.integrator_substeps < 1) return "integrator_substeps must be at least 1";
  if (!positive(s.gps_std_m) || !positive(s.tractor_steering_std_rad) || !positive(s.trailer_steering_std_rad) ||
      !positive(s.held_steering_std_rad)) {
    return "measurement standard deviations must be positive and finite";
  }
  if (!positive(s.position_process_std_m) || !positive(s.yaw_process_std_rad) || !positive(s.slip_process_std)) {
    return "process noise densities must be positive and finite";
  }
  if (!positive(s.initial_yaw_std_rad) || !positive(s.initial_slip_std)) {
    return "initial standard deviations must be positive and finite";
  }
  if (!std::isfinite(s.slip_min) || !std::isfinite(s.slip_max) || !(s.slip_min < s.slip_max)) {
    return "slip bounds must be finite with slip_min < slip_max";
  }
  if (!(s.initial_slip > s.slip_min && s.initial_slip < s.slip_max)) return "initial_slip must lie strictly inside the bounds";
  if (!(s.max_abs_slip_logit > 0.0) || !std::isfinite(s.max_abs_slip_logit)) return "max_abs_slip_logit must be finite and > 0";
  if (!positive(s.max_logit_process_std)) return "max_logit_process_std must be positive";
  if (!positive(s.min_body_separation_m) || !std::isfinite(s.max_body_separation_m) ||
      !(s.min_body_separation_m < s.max_body_separation_m) || !positive(s.max_abs_yaw_difference_rad)) {
    return "body separation and yaw difference bounds must be positive with min < max";
  }
  if (!positive(s.outlier_gate_sigma) || !positive(s.outlier_min_jump_m)) return "outlier gates must be positive";
  if (!positive(s.max_abs_coordinate_m) || !std::isfinite(s.min_speed_mps) || !std::isfinite(s.max_speed_mps) ||
      !(s.min_speed_mps < s.max_speed_mps) || !positive(s.max_abs_tractor_steering_rad) ||
      !positive(s.max_abs_trailer_steering_rad) || !positive(s.max_abs_hitch_angle_rad)) {
    return "sensor ranges must be finite and non-empty";
  }
  if (!positive(s.dead_reckoning_after_s) || !positive(s.kappa_excitation_rad)) {
    return "dead_reckoning_after_s and kappa_excitation_rad must be positive";
  }
  if (!positive(s.divergence_step) || s.divergence_ticks < 1) return "divergence detection needs a positive step and tick count";
  if (s.qp_max_iterations < 1 || !positive(s.qp_tolerance)) return "QP iterations and tolerance must be positive";
  return {};
}

}  // namespace hitch::nmhe
