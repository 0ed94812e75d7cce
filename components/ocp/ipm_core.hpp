#pragma once
// The primal-dual interior point method shared by hitch's QP backends: Mehrotra's
// predictor-corrector (as HPIPM) on the OCP QP of qp.hpp, with every inequality written as
// c(z) - t = 0, t >= 0, lam >= 0, t .* lam -> 0 (an infeasible-start method, so equal lower
// and upper bounds need no special case). Per stage the inequalities are, in this order:
//
//   u - lbu >= 0,  ubu - u >= 0,  x + sl - lbx >= 0,  ubx + su - x >= 0,  sl >= 0,  su >= 0
//
// Absent bounds (|b| >= kInfinity) are masked out (t = 1, lam = 0, never updated). The soft
// slacks sl, su and all (t, lam) are eliminated per component, so the backend only sees the
// stage QP of ipm_newton_solver.hpp. Everything is sized in the constructor; solve() and
// resolve_with_initial_state() never allocate, never throw.
//
// Sign conventions of the returned multipliers (the Lagrangian the KKT tests check):
//   L = f(z) + sum_k pi_k'(A_k x_k + B_k u_k + b_k - x_{k+1}) - sum_i lam_i c_i(z)
#include <Eigen/Core>

#include <span>
#include <type_traits>
#include <vector>

#include "components/ocp/ipm_newton_solver.hpp"
#include "components/ocp/qp.hpp"

namespace hitch::ocp {

template <int NX, int NU>
class IpmCore {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  static constexpr int kStageInequalities = 2 * NU + 4 * NX;
  using IneqArray = Eigen::Array<double, kStageInequalities, 1>;

  explicit IpmCore(int horizon);

  int horizon() const noexcept { return horizon_; }

  // Cold start (x, u = 0; t = max(c(z), 1), lam = 1 / t). Keeps `qp` by address, and the
  // final iterate, for resolve_with_initial_state(). Pre-solve rejections (non-finite data,
  // lbu > ubu, a problem or solution of another horizon) return kNonFiniteInput or
  // kInfeasible and leave `solution` untouched, status field included.
  SolveStatus solve(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                    const SolveBudget& budget, IpmNewtonSolver<NX, NU>& newton) noexcept;

  // Preparation of the next real-time iteration: `qp` linearizes around the last solution
  // shifted by one stage (OcpSolver::prepare after a feedback), so the kept iterate, shifted
  // alike, is a close guess: primal part zero (the linearization point), pi and lam taken
  // from the next stage (the last stage repeats), t = c(0); t is lifted to at least
  // kShiftedStartFloor and t lam to its square, since a converged iterate's zeros leave no room
  // to move. Without a kept iterate, a cold start. Same rejections as solve().
  SolveStatus solve_shifted(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution, const SolveBudget& budget,
                            IpmNewtonSolver<NX, NU>& newton) noexcept;

  // Factorizes the Newton system at the kept final iterate (preparation phase of an RTI).
  // Returns false if there is no kept iterate (or the factorization failed).
  bool prepare_resolve(IpmNewtonSolver<NX, NU>& newton) noexcept;

  // Feedback phase: re-solves the last QP with x_0 = initial_state from the kept iterate.
  // After prepare_resolve(), it first takes up to 3 full steps with the kept factorization
  // (only right-hand-side and forward sweeps: at a converged iterate that factorization is
  // the one of the QP with its active set as equalities, and the QP is linear in x_0); if
  // they converge the solve is done. If a bound changes status, it restores the kept
  // iterate, recentres it (t, lam >= 1e-3) and runs ordinary interior point iterations. The
  // last QP must have had a fixed initial state and must still be alive and unchanged;
  // otherwise, or before any solve, returns kNonFiniteInput and touches nothing.
  SolveStatus resolve_with_initial_state(const VecX& initial_state, QpSolution<NX, NU>& solution,
                                         const SolveBudget& budget,
                                         IpmNewtonSolver<NX, NU>& newton) noexcept;

 private:
  struct Residuals {
    double stationarity = 0.0;
    double dynamics = 0.0;
    double inequality = 0.0;
    double complementarity = 0.0;      // mean of t .* lam over the present inequalities (mu)
    // Converged means every pair complementary: with the mean alone, a nearly degenerate
    // bound can stop the method with the primal solution still 1e-5 away.
    double max_complementarity = 0.0;
    double complementarity_sum = 0.0;  // sum of t .* lam over the present inequalities
    double max() const noexcept;
  };

  SolveStatus check_input(const OcpQp<NX, NU>& qp, const QpSolution<NX, NU>& solution) const noexcept;
  void set_masks(const OcpQp<NX, NU>& qp) noexcept;
  void cold_start(const OcpQp<NX, NU>& qp) noexcept;
  bool shifted_start(const OcpQp<NX, NU>& qp) noexcept;  // false (nothing usable) on a non-finite kept iterate
  void recentre_for_warm_start() noexcept;
  SolveStatus iterate(const SolveBudget& budget, IpmNewtonSolver<NX, NU>& newton,
                      QpSolution<NX, NU>& solution, int iterations) noexcept;
  bool tangential_step(const SolveBudget& budget, IpmNewtonSolver<NX, NU>& newton) noexcept;
  void save_iterate() noexcept;
  void restore_iterate() noexcept;
  // The residual vectors and their norms at the iterate; the stage-0 form recomputes stage 0
  // only, valid when x_0 alone changed since the last compute_residuals().
  Residuals compute_residuals() noexcept;
  Residuals residuals_after_initial_state_change() noexcept;
  void stage_residuals(int k, Residuals& res) noexcept;  // stage k's, accumulated into res
  Residuals with_first_stage(const Residuals& first, const Residuals& rest) const noexcept;
  void compute_hessian_diagonals() noexcept;
  void compute_gradients(bool corrector, double sigma_mu) noexcept;
  // The slack and inequality parts of the step from (dx, du), with the longest step to the
  // boundary (t + a dt >= 0, lam + a dlam >= 0) and whether every component is finite.
  // Also sum(t .* dlam + lam .* dt) and sum(dt .* dlam), for the predictor's mu_affine.
  struct StepSummary {
    double max_step;
    bool finite;
    double complementarity_slope;
    double complementarity_curvature;
  };
  StepSummary recover_step() noexcept;
  // t, lam >= floor on the present inequalities (t = 1, lam = 0 on the absent ones).
  void clamp_away_from_zero(double floor) noexcept;
  void take_step(double alpha) noexcept;
  void write_solution(QpSolution<NX, NU>& solution, SolveStatus status, int iterations,
                      const Residuals& residuals) const noexcept;
  double objective() const noexcept;

  IneqArray constraint_product(int k, const VecX& dx, const VecU& du, const VecX& dsl,
                               const VecX& dsu) const noexcept;
  // The first M rows of constraint_product (M = 2 NU: the input bounds only).
  template <int M>
  Eigen::Array<double, M, 1> constraint_rows(int k, const VecX& dx, const VecU& du, const VecX& dsl,
                                             const VecX& dsu) const noexcept;

  // Calls f(std::integral_constant<int, M>{}) with M the number of leading inequality rows of
  // stage kk that can be present: all, or 2 NU when the stage has no state bound (the NMPC
  // problems and the reference QPs have none: the other 4 NX rows would be masked work).
  template <class F>
  auto with_rows(std::size_t kk, F&& f) const {
    if (state_bounded_[kk]) return f(std::integral_constant<int, kStageInequalities>{});
    return f(std::integral_constant<int, 2 * NU>{});
  }

  int horizon_;
  const OcpQp<NX, NU>* qp_ = nullptr;
  bool have_iterate_ = false;
  bool factorization_at_iterate_ = false;
  // The residual vectors are those of the iterate (else stale), and
  // later_stage_residuals_ holds the norms over stages 1..N (with every stage's complementarity).
  bool residuals_at_iterate_ = false;
  Residuals later_stage_residuals_;
  int present_inequalities_ = 0;

  // Iterate.
  std::vector<VecX> x_, sl_, su_, pi_;
  std::vector<VecU> u_;
  std::vector<IneqArray> t_, lam_;
  // Problem-derived per stage: masks (1 present, 0 absent) and offsets d in c(z) = G z - d,
  // and whether any state bound is present (else the slack and state rows are skipped).
  std::vector<IneqArray> mask_, offset_;
  std::vector<unsigned char> state_bounded_;
  // Residuals at the iterate.
  std::vector<VecX> res_x_, res_sl_, res_su_, res_dyn_;
  std::vector<VecU> res_u_;
  std::vector<IneqArray> res_ineq_;
  // Newton system and step.
  std::vector<IneqArray> weight_, rho_;
  std::vector<VecX> inv_diag_sl_, inv_diag_su_, grad_sl_, grad_su_;
  std::vector<VecX> hess_x_diag_, grad_x_, dx_, dpi_, dsl_, dsu_;
  std::vector<VecU> hess_u_diag_, grad_u_, du_;
  std::vector<IneqArray> dt_, dlam_, dt_aff_, dlam_aff_;
  // The kept iterate, restored when the feedback re-solve meets a changed active set.
  std::vector<VecX> saved_x_, saved_pi_, saved_sl_, saved_su_;
  std::vector<VecU> saved_u_;
  std::vector<IneqArray> saved_t_, saved_lam_;
};

extern template class IpmCore<6, 2>;
extern template class IpmCore<6, 1>;
extern template class IpmCore<3, 1>;
extern template class IpmCore<9, 2>;

}  // namespace hitch::ocp
