#pragma once
// Nonlinear least-squares costs: 0.5 (h(x,u,p) - y_ref)' W (h(x,u,p) - y_ref) with diagonal W,
// and their Gauss-Newton model (Hessian J'WJ, gradient J'W res) in the QP's stage blocks.
// 0.5 W is the convention of qp.hpp; the paper writes ||.||^2_Q, so hitch's objective is half
// the paper's J for the same weights (same minimizer).
#include <Eigen/Core>

#include "components/ocp/qp.hpp"

namespace hitch::ocp {

template <int NY>
using ResidualWeight = Eigen::Matrix<double, NY, 1>;  // diagonal of W, every entry >= 0

template <int NY>
double nls_value(const Eigen::Matrix<double, NY, 1>& residual, const ResidualWeight<NY>& weight) noexcept {
  return 0.5 * residual.cwiseProduct(weight).dot(residual);
}

// Adds the Gauss-Newton model of a stage term to the QP stage (around the linearization point).
template <int NX, int NU, int NY>
void add_gauss_newton_stage(const Eigen::Matrix<double, NY, 1>& residual,
                            const Eigen::Matrix<double, NY, NX>& jac_x,
                            const Eigen::Matrix<double, NY, NU>& jac_u, const ResidualWeight<NY>& weight,
                            QpStage<NX, NU>& stage) noexcept {
  // lazyProduct: at these sizes Eigen would otherwise pick its general (packing) GEMM kernel.
  const Eigen::Matrix<double, NY, NX> w_jac_x = weight.asDiagonal() * jac_x;
  const Eigen::Matrix<double, NY, NU> w_jac_u = weight.asDiagonal() * jac_u;
  stage.Q.noalias() += jac_x.transpose().lazyProduct(w_jac_x);
  stage.S.noalias() += jac_u.transpose().lazyProduct(w_jac_x);
  stage.R.noalias() += jac_u.transpose().lazyProduct(w_jac_u);
  stage.q.noalias() += w_jac_x.transpose() * residual;
  stage.r.noalias() += w_jac_u.transpose() * residual;
}

template <int NX, int NU, int NY>
void add_gauss_newton_terminal(const Eigen::Matrix<double, NY, 1>& residual,
                               const Eigen::Matrix<double, NY, NX>& jac_x, const ResidualWeight<NY>& weight,
                               QpStage<NX, NU>& stage) noexcept {
  const Eigen::Matrix<double, NY, NX> w_jac_x = weight.asDiagonal() * jac_x;
  stage.Q.noalias() += jac_x.transpose().lazyProduct(w_jac_x);
  stage.q.noalias() += w_jac_x.transpose() * residual;
}

// Penalty of the soft state bounds, as qp.hpp defines it, for the state x.
template <int NX>
double soft_bound_penalty(const Eigen::Matrix<double, NX, 1>& x, const Eigen::Matrix<double, NX, 1>& lower,
                          const Eigen::Matrix<double, NX, 1>& upper,
                          const Eigen::Matrix<double, NX, 1>& slack_linear,
                          const Eigen::Matrix<double, NX, 1>& slack_quadratic) noexcept {
  double penalty = 0.0;
  for (int i = 0; i < NX; ++i) {
    double violation = 0.0;
    if (lower(i) > -kInfinity && x(i) < lower(i)) violation = lower(i) - x(i);
    if (upper(i) < kInfinity && x(i) > upper(i)) violation = x(i) - upper(i);
    penalty += slack_linear(i) * violation + 0.5 * slack_quadratic(i) * violation * violation;
  }
  return penalty;
}

}  // namespace hitch::ocp
