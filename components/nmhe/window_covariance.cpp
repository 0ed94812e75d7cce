#include "components/nmhe/window_covariance.hpp"

#include <Eigen/LU>

namespace hitch::nmhe {

namespace {

// Kalman update with a fix of one body: H selects (x, y) at `first`, R = variance * I.
void update_body(int first, double variance, Covariance& p) noexcept {
  const Eigen::Matrix2d innovation = p.block<2, 2>(first, first) + variance * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, NmheModel::kStates, 2> gain = p.middleCols<2>(first) * innovation.inverse();
  const Eigen::Matrix<double, 2, NmheModel::kStates> rows = p.middleRows<2>(first);
  p -= gain.lazyProduct(rows);
  p = 0.5 * (p + p.transpose()).eval();
}

}  // namespace

void update_with_fixes(const NodeMeasurement& node, Covariance& covariance) noexcept {
  const double s_tractor = node.sqrt_weight(kResidualTractorX);
  const double s_trailer = node.sqrt_weight(kResidualTrailerX);
  if (s_tractor > 0.0) update_body(kTractorX, 1.0 / (s_tractor * s_tractor), covariance);
  if (s_trailer > 0.0) update_body(kTrailerX, 1.0 / (s_trailer * s_trailer), covariance);
}

void propagate(const NmheModel::StateJacobian& a, const NmheModel::InputJacobian& b, const NodeMeasurement& node,
               const Eigen::Matrix<double, NmheModel::kStates, 1>& process_variance, Covariance& covariance) noexcept {
  Eigen::Vector2d input_variance;
  for (int i = 0; i < 2; ++i) {
    const double s = node.sqrt_weight(kResidualTractorSteering + i);
    input_variance(i) = s > 0.0 ? 1.0 / (s * s) : 1.0;  // no weight at all: a radian of doubt
  }
  // lazyProduct: coefficient-wise products beat Eigen's blocked GEMM at 9 x 9.
  const Covariance ap = a.lazyProduct(covariance);
  const NmheModel::InputJacobian b_scaled = b * input_variance.asDiagonal();
  covariance = ap.lazyProduct(a.transpose()) + b_scaled.lazyProduct(b.transpose());
  covariance.diagonal() += process_variance;
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
}

void window_covariance(const ocp::OcpQp<NmheModel::kStates, NmheModel::kInputs>& qp,
                       std::span<const NodeMeasurement> nodes, const Covariance& prior,
                       const Eigen::Matrix<double, NmheModel::kStates, 1>& process_variance,
                       Covariance& next_prior, Covariance& current) noexcept {
  const int horizon = qp.horizon();
  current = prior;
  for (int k = 0; k <= horizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    update_with_fixes(nodes[i], current);
    if (k == horizon) break;
    propagate(qp.stages[i].A, qp.stages[i].B, nodes[i], process_variance, current);
    if (k == 0) next_prior = current;
  }
}

}  // namespace hitch::nmhe
