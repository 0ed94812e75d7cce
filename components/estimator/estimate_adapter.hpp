#pragma once
// Fills the supervisor's estimator and GPS-jump inputs from an nmhe::Estimate. Kept out of
// supervisor_inputs.hpp so that the supervisor's own headers need no Eigen.
#include "components/nmhe/nmhe_types.hpp"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::supervisor {

static_assert(static_cast<int>(EstimatorStatus::kRejectedFrame) ==
              static_cast<int>(nmhe::NmheStatus::kRejectedFrame));

// heartbeat: the caller's count of estimates produced (the Estimate itself has none).
inline EstimatorInput to_estimator_input(const nmhe::Estimate& estimate, std::uint64_t heartbeat) noexcept {
  EstimatorInput in;
  in.present = true;
  in.status = static_cast<EstimatorStatus>(estimate.status);
  in.heartbeat = heartbeat;
  in.tractor_position_drms_m = estimate.tractor_position_drms_m;
  in.trailer_position_drms_m = estimate.trailer_position_drms_m;
  in.dead_reckoning = estimate.dead_reckoning;
  in.prior_resets = estimate.prior_resets;
  in.accepted_fix_age_s = {estimate.tractor_fix_age_s, estimate.trailer_fix_age_s};
  in.tractor_x_m = estimate.state(0);
  in.tractor_y_m = estimate.state(1);
  in.tractor_yaw_rad = estimate.state(2);
  in.trailer_x_m = estimate.state(3);
  in.trailer_y_m = estimate.state(4);
  in.trailer_yaw_rad = estimate.state(5);
  in.trailer_slip_eta = estimate.state(8);
  in.tractor_slip_mu = estimate.state(6);
  return in;
}

}  // namespace hitch::supervisor
