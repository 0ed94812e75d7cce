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
// Products that yield state-sized columns are formed in the padded columns (P B, P A_j, K'v,
// P v, Y'Y): with P symmetric, B'P A = (A'P B)' and the gain is kept as K', so that every
// product of the recursion that is NX long runs down such columns.

template <int NX, int NU>
RiccatiRecursion<NX, NU>::RiccatiRecursion(int horizon)
    : horizon_(horizon),
      cost_to_go_hessian_(static_cast<std::size_t>(horizon) + 1, PadXX::Zero()),
      feedback_gain_t_(static_cast<std::size_t>(horizon) + 1, PadXU::Zero()),
      input_hessian_llt_(static_cast<std::size_t>(horizon) + 1),
      cost_to_go_gradient_(static_cast<std::size_t>(horizon) + 1, PadX::Zero()),
      feedforward_(static_cast<std::size_t>(horizon) + 1, VecU::Zero()),
      transition_structure_(static_cast<std::size_t>(horizon) + 1) {}

template <int NX, int NU>
bool RiccatiRecursion<NX, NU>::factorize(const OcpQp<NX, NU>& qp, std::span<const VecX> hess_x_diag,
                                         std::span<const VecU> hess_u_diag) noexcept {
  const int n = horizon_;
  const bool x0_free = !qp.initial_state_fixed;
  // Symmetric (Q_N's lower triangle), as every P_k below: the structured A'PA relies on it.
  auto terminal = cost_to_go_hessian_[static_cast<std::size_t>(n)].template topRows<NX>();
  terminal = qp.stages[static_cast<std::size_t>(n)].Q;
  terminal.template triangularView<Eigen::StrictlyUpper>() = terminal.transpose();
  terminal.diagonal() += hess_x_diag[static_cast<std::size_t>(n)];

  for (int k = n - 1; k >= 0; --k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& stage = qp.stages[kk];
    const PadXX& next = cost_to_go_hessian_[kk + 1];
    TransitionStructure<NX>& structure = transition_structure_[kk];
    structure.analyse(stage.A);
    PadXU p_b;  // P B, the transpose of B'P
    p_b.noalias() = next.lazyProduct(stage.B);
    MatUU input_hessian = stage.R;
    input_hessian.noalias() += stage.B.transpose().lazyProduct(p_b.template topRows<NX>());
    input_hessian.diagonal() += hess_u_diag[kk];
    input_hessian.diagonal().array() += kRiccatiRegularization;
    auto& llt = input_hessian_llt_[kk];
    if (!llt.compute(input_hessian)) return false;
    if (k == 0 && !x0_free) break;  // x_0 is data: neither K_0 nor P_0 is ever used

    // With Rbar = L L' and Y' = (S' + A'P B) L^{-T}: K' = -Y' L^{-1} and
    // P_k = Q + A'P A - Y'Y (the Schur complement, symmetric by construction: its lower
    // triangle is mirrored, so that rounding leaves no asymmetry behind).
    PadXX& hessian = cost_to_go_hessian_[kk];
    std::array<PadX, NX> p_a;
    structure.congruence(stage.A, next, stage.Q, hessian, p_a);
    PadXU cross_t;
    if (structure.structured()) {
      // A'P B = P B except the listed rows j, (P A_j)'B.
      cross_t = p_b;
      for (int c = 0; c < structure.column_count(); ++c) {
        cross_t.row(structure.column(c)).noalias() =
            p_a[static_cast<std::size_t>(c)].template head<NX>().transpose().lazyProduct(stage.B);
      }
    } else {
      cross_t.template topRows<NX>().noalias() = stage.A.transpose().lazyProduct(p_b.template topRows<NX>());
      if constexpr (kPaddedStates > NX) cross_t.template bottomRows<kPaddedStates - NX>().setZero();
    }
    cross_t.template topRows<NX>() += stage.S.transpose();
    llt.solve_lower_transposed_right_in_place(cross_t);  // Y'
    PadXU& gain_t = feedback_gain_t_[kk];
    gain_t = -cross_t;
    llt.solve_upper_transposed_right_in_place(gain_t);
    hessian.noalias() -= cross_t.lazyProduct(cross_t.template topRows<NX>().transpose());
    // After the whole-column update: the diagonal's single-element stores, followed by that
    // update's whole-register loads of the same columns, would make the loads wait (failed
    // store forwarding).
    hessian.diagonal() += hess_x_diag[kk];
    auto hessian_block = hessian.template topRows<NX>();
    hessian_block.template triangularView<Eigen::StrictlyUpper>() = hessian_block.transpose();
  }
  if (x0_free) {
    MatXX initial = cost_to_go_hessian_[0].template topRows<NX>();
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
  cost_to_go_gradient_[static_cast<std::size_t>(n)].template head<NX>() = grad_x[static_cast<std::size_t>(n)];
  for (int k = n - 1; k >= 0; --k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& stage = qp.stages[kk];
    PadX propagated = cost_to_go_gradient_[kk + 1];
    propagated.noalias() += cost_to_go_hessian_[kk + 1].lazyProduct(dyn_residual[kk]);
    VecU input_gradient = grad_u[kk];
    input_gradient.noalias() += stage.B.transpose().lazyProduct(propagated.template head<NX>());
    VecU& feedforward = feedforward_[kk];
    feedforward = -input_gradient;
    input_hessian_llt_[kk].solve_in_place(feedforward);
    if (k == 0 && !x0_free) break;
    // Formed in a local and stored once: the stage before loads p_k as whole registers, and a
    // load that spans several narrower stores still in flight waits for them.
    PadX gradient = feedback_gain_t_[kk].lazyProduct(input_gradient);
    gradient.template head<NX>() += grad_x[kk];
    gradient.template head<NX>().noalias() += stage.A.transpose().lazyProduct(propagated.template head<NX>());
    cost_to_go_gradient_[kk] = gradient;
  }

  if (x0_free) {
    dx[0] = -cost_to_go_gradient_[0].template head<NX>();
    initial_hessian_llt_.solve_in_place(dx[0]);
  } else {
    dx[0].setZero();
  }
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& stage = qp.stages[kk];
    du[kk] = feedforward_[kk];
    if (k > 0 || x0_free) {
      du[kk].noalias() += feedback_gain_t_[kk].template topRows<NX>().transpose().lazyProduct(dx[kk]);
    }
    VecX& next_dx = dx[kk + 1];
    next_dx = dyn_residual[kk];
    next_dx.noalias() += stage.A * dx[kk];
    next_dx.noalias() += stage.B * du[kk];
    PadX multiplier = cost_to_go_gradient_[kk + 1];
    multiplier.noalias() += cost_to_go_hessian_[kk + 1].lazyProduct(next_dx);
    dpi[kk] = multiplier.template head<NX>();
  }
  du[static_cast<std::size_t>(n)].setZero();
}

template class RiccatiRecursion<6, 2>;
template class RiccatiRecursion<6, 1>;
template class RiccatiRecursion<3, 1>;
template class RiccatiRecursion<9, 2>;

}  // namespace hitch::ocp
