#pragma once
// Configuration and per-node data of the paper's four NMPC problems (section 3), in domain
// units. Defaults are the paper's: Q diag(0.5, 0.5, 0), R 5, S diag(5, 5, 0) on (x, y, yaw),
// rho 0.9 / 0.1, |delta_t| <= 35 deg, |delta_i| <= 25 deg, horizon 3 s in 15 intervals.
#include <memory>
#include <numbers>
#include <string>

#include "components/model/drawbar_coupling.hpp"
#include "components/model/vehicle_parameters.hpp"

namespace hitch::nmpc {

inline constexpr double kDegree = std::numbers::pi / 180.0;

// The cooperative tractor's prediction model: eq. (1) (kinematic), or eq. (1) with the drawbar's
// reaction from the trailer's plan on the tractor (coupled, components/model/coupled_tractor_model.hpp).
enum class CooperativeTractorModel : unsigned char { kKinematic, kCoupled };

struct NmpcConfig {
  int intervals = 15;
  double interval_s = 0.2;
  int integrator_substeps = 1;
  // Weights on (x, y, yaw) of one body. The paper's yaw weight is 0; 1e-6 (as in the reference
  // QPs of /work/shared/bench) keeps the state Hessian definite and is negligible next to 0.5.
  double position_weight = 0.5;
  double yaw_weight = 1e-6;
  double input_weight = 5.0;          // on steering minus its reference (the last measured steering)
  double terminal_position_weight = 5.0;
  double terminal_yaw_weight = 1e-6;
  double tractor_cost_share = 0.9;    // rho1, cooperative tractor (eq. 8)
  double trailer_cost_share = 0.1;    // rho2
  double tractor_steer_limit_rad = 35.0 * kDegree;
  double trailer_steer_limit_rad = 25.0 * kDegree;
  model::VehicleGeometry geometry{};
  // Kinematic by default: on the kinematic plant there is no drawbar force to predict, and on
  // the dynamic plant the coupled prediction (the push's change) tracks as eq. (1) does, within
  // about 0.1 cm on the suite (docs/results.md).
  CooperativeTractorModel cooperative_tractor_model = CooperativeTractorModel::kKinematic;
  model::DrawbarCoupling drawbar{};
};

// An empty string if usable, else what is wrong.
std::string validate(const NmpcConfig& config);

// The reference of one node: position (and, with the tiny default yaw weight, heading) of each body.
struct NodeReference {
  double tractor_x_m = 0.0;
  double tractor_y_m = 0.0;
  double tractor_yaw_rad = 0.0;
  double trailer_x_m = 0.0;
  double trailer_y_m = 0.0;
  double trailer_yaw_rad = 0.0;
};

// Measured exogenous signals and estimated slip parameters at one node.
struct NodeSignals {
  double speed_mps = 1.0;
  double hitch_angle_rad = 0.0;
  double longitudinal_slip = 1.0;   // mu
  double tractor_side_slip = 1.0;   // kappa
  double trailer_side_slip = 1.0;   // eta
};

// The input reference of the R term: the last measured steering angles.
struct MeasuredSteering {
  double tractor_rad = 0.0;
  double trailer_rad = 0.0;
};

}  // namespace hitch::nmpc
