#pragma once
// The covariance side of the estimator: an extended Kalman filter run over the window along
// the linearization of the last real-time iteration. Its first step is the smoothed EKF
// update of the arrival cost (Robertson, Lee and Rawlings 1996: the prior of the next window
// from the sensitivities of this one); its last gives the uncertainty of the current estimate.
#include <Eigen/Core>

#include <span>

#include "components/nmhe/nmhe_model.hpp"
#include "components/ocp/qp.hpp"

namespace hitch::nmhe {

using Covariance = Eigen::Matrix<double, NmheModel::kStates, NmheModel::kStates>;
using NodeVector = Eigen::Matrix<double, kNodeResiduals, 1>;

// The measurements of one node of the window, as the residuals of nmhe_model.hpp see them.
struct NodeMeasurement {
  NodeVector value = NodeVector::Zero();        // y_m: positions, steering angles
  NodeVector sqrt_weight = NodeVector::Zero();  // 1/sigma; 0 drops the residual
  double speed_mps = 0.0;
  double hitch_angle_rad = 0.0;
};

// Measurement update with the fixes present at `node` (those with a non-zero weight).
void update_with_fixes(const NodeMeasurement& node, Covariance& covariance) noexcept;

// Time update over one interval: P+ = A P A' + B diag(1/s_u^2) B' + diag(process_variance).
void propagate(const NmheModel::StateJacobian& a, const NmheModel::InputJacobian& b, const NodeMeasurement& node,
               const Eigen::Matrix<double, NmheModel::kStates, 1>& process_variance, Covariance& covariance) noexcept;

// Runs the filter over nodes 0..N from the prior of x_0. next_prior: the covariance of x_1
// (after node 0's fixes), the arrival cost of the next window. current: of x_N.
void window_covariance(const ocp::OcpQp<NmheModel::kStates, NmheModel::kInputs>& qp,
                       std::span<const NodeMeasurement> nodes, const Covariance& prior,
                       const Eigen::Matrix<double, NmheModel::kStates, 1>& process_variance,
                       Covariance& next_prior, Covariance& current) noexcept;

}  // namespace hitch::nmhe
