#pragma once
// The Riccati recursion that solves the IPM's Newton system (ipm_newton_solver.hpp).
// factorize(): backward sweep of the cost-to-go Hessians P_k and feedback gains K_k;
// solve(): backward sweep of the cost-to-go gradients p_k, then forward sweep of the step.
#include <Eigen/Core>

#include <vector>

#include "components/ocp/ipm_newton_solver.hpp"
#include "components/ocp/small_cholesky.hpp"
#include "components/ocp/transition_structure.hpp"

namespace hitch::ocp {

template <int NX, int NU>
class RiccatiRecursion final : public IpmNewtonSolver<NX, NU> {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  // From 6 states up the recursion's own state-sized columns are padded to a multiple of 4
  // rows (zeros), so that each is a whole number of AVX registers: a 6-row column is otherwise
  // three 2-wide operations. The 3-state models' columns are not: the products that fill them
  // (A'PB, Q + A'PA) are element by element there, and padded, every whole-register load after
  // such stores waits for them (failed store forwarding), which costs the trailer's sample 6 %
  // more than the 2-wide and scalar operations of unpadded columns.
  static constexpr int kPaddedStates = NX < 6 ? NX : (NX + 3) / 4 * 4;
  using PadX = Eigen::Matrix<double, kPaddedStates, 1>;
  using PadXX = Eigen::Matrix<double, kPaddedStates, NX>;
  using PadXU = Eigen::Matrix<double, kPaddedStates, NU>;

  explicit RiccatiRecursion(int horizon);

  bool factorize(const OcpQp<NX, NU>& qp, std::span<const VecX> hess_x_diag,
                 std::span<const VecU> hess_u_diag) noexcept override;
  void solve(const OcpQp<NX, NU>& qp, std::span<const VecX> grad_x, std::span<const VecU> grad_u,
             std::span<const VecX> dyn_residual, std::span<VecX> dx, std::span<VecU> du,
             std::span<VecX> dpi) noexcept override;

 private:
  int horizon_;
  std::vector<PadXX> cost_to_go_hessian_;   // P_k, k = 0..N
  // K_k' (K_k = -Rbar_k^{-1} Sbar_k): held transposed, so that K'v and the products that
  // form it run down columns.
  std::vector<PadXU> feedback_gain_t_;
  std::vector<SmallCholesky<NU>> input_hessian_llt_;  // Rbar_k = R_k + B_k' P_{k+1} B_k
  std::vector<PadX> cost_to_go_gradient_;   // p_k
  std::vector<VecU> feedforward_;           // -Rbar_k^{-1} rbar_k
  SmallCholesky<NX> initial_hessian_llt_;   // P_0, only for a free initial state
  std::vector<TransitionStructure<NX>> transition_structure_;  // of A_k, analysed by factorize()
};

extern template class RiccatiRecursion<6, 2>;
extern template class RiccatiRecursion<6, 1>;
extern template class RiccatiRecursion<3, 1>;
extern template class RiccatiRecursion<9, 2>;

}  // namespace hitch::ocp
