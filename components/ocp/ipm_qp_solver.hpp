#pragma once
// A QP backend: the interior point method of ipm_core.hpp with its Newton systems solved by
// `Newton` (an IpmNewtonSolver: riccati_ipm_recursion.hpp or sparse_ldl_ipm_kkt.hpp). The
// backends are aliases of this class (riccati_ipm.hpp, sparse_ldl_ipm.hpp).
//
// Real-time iteration uses four calls:
//   solve(qp, sol, budget)                          cold solve (first sample, SQP)
//   solve_shifted(qp, sol, budget)                  preparation: the next sample's QP, warm
//                                                   started from the kept iterate shifted by a stage
//   prepare_resolve()                               preparation: factorize at the final iterate
//   resolve_with_initial_state(x0, sol, budget)     feedback: same QP, measured x0, warm start
// The factorization does not depend on x0, so the first feedback iteration reuses it (only
// the right-hand-side and forward sweeps run).
#include "components/ocp/ipm_core.hpp"
#include "components/ocp/qp.hpp"

namespace hitch::ocp {

template <int NX, int NU, class Newton>
class IpmQpSolver final : public QpSolver<NX, NU> {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;

  explicit IpmQpSolver(int horizon) : core_(horizon), newton_(horizon) {}

  // Cold start; see IpmCore::solve (the QP is kept by address for the warm re-solve).
  SolveStatus solve(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                    const SolveBudget& budget) noexcept override {
    return core_.solve(qp, solution, budget, newton_);
  }

  SolveStatus solve_shifted(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                            const SolveBudget& budget) noexcept {
    return core_.solve_shifted(qp, solution, budget, newton_);
  }

  bool prepare_resolve() noexcept { return core_.prepare_resolve(newton_); }

  SolveStatus resolve_with_initial_state(const VecX& initial_state, QpSolution<NX, NU>& solution,
                                         const SolveBudget& budget) noexcept {
    return core_.resolve_with_initial_state(initial_state, solution, budget, newton_);
  }

  int horizon() const noexcept { return core_.horizon(); }
  const Newton& newton_solver() const noexcept { return newton_; }

 private:
  IpmCore<NX, NU> core_;
  Newton newton_;
};

}  // namespace hitch::ocp
