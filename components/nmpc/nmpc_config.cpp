#include "components/nmpc/nmpc_config.hpp"

#include <cmath>

namespace hitch::nmpc {
namespace {
bool positive(double value) { return std::isfinite(value) && value > 0.0; }
bool nonnegative(double value) { return std::isfinite(value) && value >= 0.0; }
}  // namespace

std::string validate(const NmpcConfig& c) {
  if (c.intervals < 1) return "intervals must be at least 1, got " + std::to_string(c.intervals);
  if (!positive(c.interval_s)) return "interval_s must be positive and finite";
  if (c.integrator_substeps < 1) return "integrator_substeps must be at least 1";
  if (!nonnegative(c.position_weight) || !nonnegative(c.yaw_weight) || !nonnegative(c.terminal_position_weight) ||
      !nonnegative(c.terminal_yaw_weight)) {
    return "state weights must be finite and >= 0";
  }
  if (!positive(c.input_weight)) return "input_weight must be positive and finite (it regularises the QP)";
  if (!nonnegative(c.tractor_cost_share) || !nonnegative(c.trailer_cost_share) ||
      c.tractor_cost_share + c.trailer_cost_share <= 0.0) {
    return "cost shares rho1, rho2 must be finite, >= 0 and not both 0";
  }
  if (!positive(c.tractor_steer_limit_rad) || !positive(c.trailer_steer_limit_rad)) {
    return "steering limits must be positive and finite";
  }
  // kappa <= 1 and |kappa delta_t| < pi/2 keep tan(kappa delta_t) of eq. (1) finite.
  if (c.tractor_steer_limit_rad >= 1.5) return "tractor steering limit must stay below 1.5 rad (tan singularity)";
  if (!positive(c.geometry.tractor_wheelbase_m) || !positive(c.geometry.trailer_length_m) ||
      !nonnegative(c.geometry.drawbar_length_m)) {
    return "vehicle lengths must be positive and finite";
  }
  const auto& d = c.drawbar;
  if (!nonnegative(d.rj1_behind_rear_axle_m) || !positive(d.rj1_to_trailer_axle_m) || !nonnegative(d.trailer_mass_kg) ||
      !nonnegative(d.trailer_cg_ahead_of_axle_m) || !positive(d.front_cornering_stiffness_n_per_rad) ||
      !positive(d.rear_cornering_stiffness_n_per_rad) || !nonnegative(d.trailer_rolling_resistance_n)) {
    return "drawbar coupling: lengths, mass and rolling resistance must be finite and >= 0, cornering stiffnesses > 0";
  }
  return {};
}

}  // namespace hitch::nmpc
