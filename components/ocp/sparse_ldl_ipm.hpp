#pragma once
// The reference QP backend: the same interior point method as RiccatiIpmSolver (ipm_core.hpp),
// with each Newton system solved as one sparse KKT system by SuiteSparse LDL
// (sparse_ldl_ipm_kkt.hpp). Slower than the Riccati recursion; it exists to cross-check it
// and for problem structures the recursion does not cover. Same warm-start API.
#include "components/ocp/ipm_core.hpp"
#include "components/ocp/qp.hpp"
#include "components/ocp/sparse_ldl_ipm_kkt.hpp"

namespace hitch::ocp {

template <int NX, int NU>
class SparseLdlIpmSolver final : public QpSolver<NX, NU> {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;

  explicit SparseLdlIpmSolver(int horizon) : core_(horizon), kkt_(horizon) {}

  SolveStatus solve(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                    const SolveBudget& budget) noexcept override {
    return core_.solve(qp, solution, budget, kkt_);
  }

  bool prepare_resolve() noexcept { return core_.prepare_resolve(kkt_); }

  SolveStatus resolve_with_initial_state(const VecX& initial_state, QpSolution<NX, NU>& solution,
                                         const SolveBudget& budget) noexcept {
    return core_.resolve_with_initial_state(initial_state, solution, budget, kkt_);
  }

  int horizon() const noexcept { return core_.horizon(); }
  const SparseLdlKkt<NX, NU>& kkt() const noexcept { return kkt_; }

 private:
  IpmCore<NX, NU> core_;
  SparseLdlKkt<NX, NU> kkt_;
};

extern template class SparseLdlIpmSolver<6, 2>;
extern template class SparseLdlIpmSolver<6, 1>;
extern template class SparseLdlIpmSolver<3, 1>;
extern template class SparseLdlIpmSolver<9, 2>;

}  // namespace hitch::ocp
