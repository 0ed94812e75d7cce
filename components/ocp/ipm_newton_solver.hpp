#pragma once
// The one thing the two QP backends do differently: solve the Newton system of an interior
// point iteration. The outer method (ipm_core.hpp) condenses every inequality and every soft
// slack into diagonal additions to Q_k and R_k and into the gradients, which leaves, per
// iteration, the equality-constrained stage QP
//
//   min  sum_k 0.5 [dx;du]' [Q_k + diag(hess_x_diag_k), S_k'; S_k, R_k + diag(hess_u_diag_k)] [dx;du]
//        + grad_x_k' dx_k + grad_u_k' du_k
//   s.t. dx_{k+1} = A_k dx_k + B_k du_k + dyn_residual_k,   dx_0 = 0 if the initial state is fixed
//
// whose multipliers are dpi_k (same sign convention as QpSolution::pi). factorize() depends on
// the Hessians only; solve() on the gradients and residuals only, so one factorization serves
// the predictor, the corrector and, for real-time iteration, the next feedback step.
#include <span>

#include "components/ocp/qp.hpp"

namespace hitch::ocp {

template <int NX, int NU>
class IpmNewtonSolver {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  virtual ~IpmNewtonSolver() = default;

  // Returns false when the condensed Hessian is not positive definite enough to factorize.
  virtual bool factorize(const OcpQp<NX, NU>& qp, std::span<const VecX> hess_x_diag,
                         std::span<const VecU> hess_u_diag) noexcept = 0;

  // Uses the last successful factorization. Sizes: x-arrays N+1, u-arrays N+1 (u[N] unused),
  // dyn_residual and dpi N.
  virtual void solve(const OcpQp<NX, NU>& qp, std::span<const VecX> grad_x,
                     std::span<const VecU> grad_u, std::span<const VecX> dyn_residual,
                     std::span<VecX> dx, std::span<VecU> du, std::span<VecX> dpi) noexcept = 0;
};

}  // namespace hitch::ocp
