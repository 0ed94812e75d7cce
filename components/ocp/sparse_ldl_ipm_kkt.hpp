#pragma once
// The IPM's Newton system (ipm_newton_solver.hpp) as one sparse symmetric quasi-definite KKT
// matrix, factorized by SuiteSparse LDL. Unknowns, stage by stage: dx_k, du_k, dpi_k.
//
//   [ H + delta I    C'       ] [dz ]   [ -grad         ]
//   [ C            -delta I   ] [dpi] = [ -dyn_residual ],   C dz = A_k dx_k + B_k du_k - dx_{k+1}
//
// The pattern (dense stage blocks, stored as both triangles) is fixed at construction, where
// AMD orders it and ldl_symbolic analyses it once; factorize() writes the values in place and
// runs ldl_numeric. The regularization delta makes the matrix quasi-definite (so LDL' exists
// for any ordering); one step of iterative refinement against the unregularized matrix
// removes its effect on the step. A fixed x_0 keeps its place in the pattern: its block
// becomes the identity, its couplings zero, its right-hand side zero.
#include <vector>

#include "components/ocp/ipm_newton_solver.hpp"

namespace hitch::ocp {

template <int NX, int NU>
class SparseLdlKkt final : public IpmNewtonSolver<NX, NU> {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  explicit SparseLdlKkt(int horizon);

  bool factorize(const OcpQp<NX, NU>& qp, std::span<const VecX> hess_x_diag,
                 std::span<const VecU> hess_u_diag) noexcept override;
  void solve(const OcpQp<NX, NU>& qp, std::span<const VecX> grad_x, std::span<const VecU> grad_u,
             std::span<const VecX> dyn_residual, std::span<VecX> dx, std::span<VecU> du,
             std::span<VecX> dpi) noexcept override;

  int dimension() const noexcept { return dimension_; }
  int factor_nonzeros() const noexcept { return lp_.empty() ? 0 : lp_.back(); }

 private:
  template <typename Emit>
  void visit_entries(const OcpQp<NX, NU>* qp, std::span<const VecX> hess_x_diag,
                     std::span<const VecU> hess_u_diag, Emit&& emit) const noexcept;
  int x_index(int k) const noexcept { return k * (2 * NX + NU); }
  int u_index(int k) const noexcept { return k * (2 * NX + NU) + NX; }
  int pi_index(int k) const noexcept { return k * (2 * NX + NU) + NX + NU; }
  void solve_in_place(std::vector<double>& rhs_to_solution) noexcept;

  int horizon_;
  int dimension_;
  int primal_dimension_;
  // The KKT matrix in compressed columns (both triangles) and where each visited entry goes.
  std::vector<int> ap_, ai_, entry_position_;
  std::vector<double> ax_, regularization_;
  // LDL' of P K P' (P from AMD).
  std::vector<int> perm_, perm_inv_, lp_, parent_, lnz_, flag_, pattern_, li_;
  std::vector<double> lx_, d_, y_;
  // Right-hand side, solution and refinement residual.
  std::vector<double> rhs_, solution_, residual_;
};

extern template class SparseLdlKkt<6, 2>;
extern template class SparseLdlKkt<6, 1>;
extern template class SparseLdlKkt<3, 1>;
extern template class SparseLdlKkt<9, 2>;

}  // namespace hitch::ocp
