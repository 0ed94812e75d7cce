#pragma once
// hitch's fast QP backend: the interior point method of ipm_core.hpp with its Newton systems
// solved by a backward Riccati recursion over the stages on fixed-size Eigen blocks (the
// structure HPIPM exploits), O(N (nx + nu)^3) per iteration.
//
// Real-time iteration uses three calls:
//   solve(qp, sol, budget)                          preparation: cold solve with the predicted x0
//   prepare_resolve()                               preparation: factorize at the final iterate
//   resolve_with_initial_state(x0, sol, budget)     feedback: same QP, measured x0, warm start
// The backward factorization does not depend on x0, so the first feedback iteration reuses
// it (only the right-hand-side sweep and the forward sweep run).
#include "components/ocp/ipm_core.hpp"
#include "components/ocp/qp.hpp"
#include "components/ocp/riccati_ipm_recursion.hpp"

namespace hitch::ocp {

template <int NX, int NU>
class RiccatiIpmSolver final : public QpSolver<NX, NU> {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;

  explicit RiccatiIpmSolver(int horizon) : core_(horizon), recursion_(horizon) {}

  // Cold start; see IpmCore::solve (the QP is kept by address for the warm re-solve).
  SolveStatus solve(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                    const SolveBudget& budget) noexcept override {
    return core_.solve(qp, solution, budget, recursion_);
  }

  bool prepare_resolve() noexcept { return core_.prepare_resolve(recursion_); }

  SolveStatus resolve_with_initial_state(const VecX& initial_state, QpSolution<NX, NU>& solution,
                                         const SolveBudget& budget) noexcept {
    return core_.resolve_with_initial_state(initial_state, solution, budget, recursion_);
  }

  int horizon() const noexcept { return core_.horizon(); }

 private:
  IpmCore<NX, NU> core_;
  RiccatiRecursion<NX, NU> recursion_;
};

extern template class RiccatiIpmSolver<6, 2>;
extern template class RiccatiIpmSolver<6, 1>;
extern template class RiccatiIpmSolver<3, 1>;
extern template class RiccatiIpmSolver<9, 2>;

}  // namespace hitch::ocp
