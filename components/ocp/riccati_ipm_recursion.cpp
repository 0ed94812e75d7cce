#include "components/ocp/riccati_ipm_recursion.hpp"

namespace hitch::ocp {
namespace {
// Added to the diagonals that are Cholesky-factorized. It only perturbs the Newton matrix:
// the IPM's residuals are exact, so the iterates still converge to the exact solution. It
// keeps P_0 factorizable when the prior of a free x_0 has a zero weight (yaw, in hitch).
constexpr double kRiccatiRegularization = 1e-10;
}  // namespace

// Matrix products are lazy (coefficient-based): Eigen's default switches to its packing GEMM
// kernel once rows + columns + depth reach 20 (9 x 9 blocks of the estimator), slower here.

template <int NX, int NU>
RiccatiRecursion<NX, NU>::RiccatiRecursion(int horizon)
    : horizon_(horizon),
      cost_to_go_hessian_(static_cast<std::size_t>(horizon) + 1, MatXX::Zero()),
      feedback_gain_(static_cast<std::size_t>(horizon) + 1, MatUX::Zero()),
      input_hessian_llt_(static_cast<std::size_t>(horizon) + 1),
      cost_to_go_gradient_(static_cast<std::size_t>(horizon) + 1, VecX::Zero()),
      feedforward_(static_cast<std::size_t>(horizon) + 1, VecU::Zero()),
      transition_structure_(static_cast<std::size_t>(horizon) + 1) {}

template <int NX, int NU>
bool RiccatiRecursion<NX, NU>::factorize(const OcpQp<NX, NU>& qp, std::span<const VecX> hess_x_diag,
                                         std::span<const VecU> hess_u_diag) noexcept {
  const int n = horizon_;
  const bool x0_free = !qp.initial_state_fixed;
  MatXX& terminal = cost_to_go_hessian_[static_cast<std::size_t>(n)];
  // Symmetric (Q_N's lower triangle), as every P_k below: the structured A'PA relies on it.
  terminal = qp.stages[static_cast<std::size_t>(n)].Q;
  terminal.template triangularView<Eigen::StrictlyUpper>() = terminal.transpose();
  terminal.diagonal() += hess_x_diag[static_cast<std::size_t>(n)];

  for (int k = n - 1; k >= 0; --k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& stage = qp.stages[kk];
    const MatXX& next = cost_to_go_hessian_[kk + 1];
    TransitionStructure<NX>& structure = transition_structure_[kk];
    structure.analyse(stage.A);
    Eigen::Matrix<double, NU, NX> bt_p;
    bt_p.noalias() = stage.B.transpose().lazyProduct(next);
    MatUU input_hessian = stage.R;
    input_hessian.noalias() += bt_p.lazyProduct(stage.B);
    input_hessian.diagonal() += hess_u_diag[kk];
    input_hessian.diagonal().array() += kRiccatiRegularization;
    auto& llt = input_hessian_llt_[kk];
    if (!llt.compute(input_hessian)) return false;
    if (k == 0 && !x0_free) break;  // x_0 is data: neither K_0 nor P_0 is ever used

    // With Rbar = L L' and Y = L^{-1} (S + B'P A): K = -L^{-T} Y and
    // P_k = Q + A'P A - Y'Y (the Schur complement, symmetric by construction: its lower
    // triangle is mirrored, so that rounding leaves no asymmetry behind).
    MatXX& hessian = cost_to_go_hessian_[kk];
    std::array<VecX, NX> p_a;
    structure.congruence(stage.A, next, hessian, p_a);
    MatUX scaled_cross = stage.S;
    if (structure.structured()) {
      // B'PA = B'P except the listed columns j, B'(P A_j).
      scaled_cross += bt_p;
      for (int c = 0; c < structure.column_count(); ++c) {
        const int j = structure.column(c);
        scaled_cross.col(j) = stage.S.col(j);
        scaled_cross.col(j).noalias() += bt_p.lazyProduct(stage.A.col(j));
      }
    } else {
      scaled_cross.noalias() += bt_p.lazyProduct(stage.A);
    }
    llt.solve_lower_in_place(scaled_cross);
    MatUX& gain = feedback_gain_[kk];
    gain = -scaled_cross;
    llt.solve_upper_in_place(gain);
    hessian += stage.Q;
    hessian.diagonal() += hess_x_diag[kk];
    // Y'Y through Y' held column-major, so that the product runs down contiguous columns.
    const Eigen::Matrix<double, NX, NU> scaled_cross_t = scaled_cross.transpose();
    hessian.noalias() -= scaled_cross_t.lazyProduct(scaled_cross_t.transpose());
    hessian.template triangularView<Eigen::StrictlyUpper>() = hessian.transpose();
  }
  if (x0_free) {
    MatXX initial = cost_to_go_hessian_[0];
    initial.diagonal().array() += kRiccatiRegularization;
    if (!initial_hessian_llt_.compute(initial)) return false;
  }
  return true;
}

template <int NX, int NU>
void RiccatiRecursion<NX, NU>::solve(const OcpQp<NX, NU>& qp, std::span<const VecX> grad_x,
                                     std::span<const VecU> grad_u,
                                     std::span<const VecX> dyn_residual, std::span<VecX> dx,
                                     std::span<VecU> du, std::span<VecX> dpi) noexcept {
  const int n = horizon_;
  const bool x0_free = !qp.initial_state_fixed;
  cost_to_go_gradient_[static_cast<std::size_t>(n)] = grad_x[static_cast<std::size_t>(n)];
  for (int k = n - 1; k >= 0; --k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& stage = qp.stages[kk];
    VecX propagated = cost_to_go_gradient_[kk + 1];
    propagated.noalias() += cost_to_go_hessian_[kk + 1] * dyn_residual[kk];
    VecU input_gradient = grad_u[kk];
    input_gradient.noalias() += stage.B.transpose() * propagated;
    VecU& feedforward = feedforward_[kk];
    feedforward = -input_gradient;
    input_hessian_llt_[kk].solve_in_place(feedforward);
    if (k == 0 && !x0_free) break;
    VecX& gradient = cost_to_go_gradient_[kk];
    gradient = grad_x[kk];
    gradient.noalias() += stage.A.transpose() * propagated;
    gradient.noalias() += feedback_gain_[kk].transpose() * input_gradient;
  }

  if (x0_free) {
    dx[0] = -cost_to_go_gradient_[0];
    initial_hessian_llt_.solve_in_place(dx[0]);
  } else {
    dx[0].setZero();
  }
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& stage = qp.stages[kk];
    du[kk] = feedforward_[kk];
    if (k > 0 || x0_free) du[kk].noalias() += feedback_gain_[kk] * dx[kk];
    dx[kk + 1] = dyn_residual[kk];
    dx[kk + 1].noalias() += stage.A * dx[kk];
    dx[kk + 1].noalias() += stage.B * du[kk];
    dpi[kk] = cost_to_go_gradient_[kk + 1];
    dpi[kk].noalias() += cost_to_go_hessian_[kk + 1] * dx[kk + 1];
  }
  du[static_cast<std::size_t>(n)].setZero();
}

template class RiccatiRecursion<6, 2>;
template class RiccatiRecursion<6, 1>;
template class RiccatiRecursion<3, 1>;
template class RiccatiRecursion<9, 2>;

}  // namespace hitch::ocp
