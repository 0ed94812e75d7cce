#pragma once
// A multiple-shooting OCP with nonlinear least-squares costs (ocp_settings.hpp), solved by
// generalized Gauss-Newton: real-time iteration (one QP per sample, split into preparation and
// feedback) or full SQP to a tolerance. The QPs go to RiccatiIpmSolver (qp helper).
//
// Real-time iteration, one sample:
//   prepare(budget)         shift the last solution by one interval (warm start), linearize
//                           along it, solve the QP for the predicted initial state x_0 of the
//                           shifted plan (after a successful feedback, the IPM starts from its
//                           final iterate shifted alike: RiccatiIpmSolver::solve_shifted) and
//                           factorize at the final IPM iterate
//   feedback(x0, budget)    embed the measured x0 (dx_0 = x0 - predicted x_0), re-solve from
//                           the kept iterate, take the full Gauss-Newton step, return u_0
// Everything is sized in the constructor: prepare, feedback and solve_sqp never allocate,
// never throw, and return a SolveStatus. Non-finite data yields kNonFiniteInput: no solve, the
// last good plan kept.
#include <Eigen/Core>

#include <span>
#include <vector>

#include "components/ocp/nls_cost.hpp"
#include "components/ocp/ocp_settings.hpp"
#include "components/ocp/qp.hpp"
#include "components/ocp/riccati_ipm.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::ocp {

template <int NU>
struct RtiFeedback {
  SolveStatus status = SolveStatus::kNonFiniteInput;
  Eigen::Matrix<double, NU, 1> input = Eigen::Matrix<double, NU, 1>::Zero();  // u_0 of the plan
  int qp_iterations = 0;
};

struct SqpSettings {
  int max_iterations = 50;
  double step_tolerance = 1e-9;  // max-norm of the Gauss-Newton step (states and inputs)
  SolveBudget qp_budget{nullptr, SolveBudget{}.deadline_ns, 100, 1e-11};
  bool shift_first = false;      // shift the previous solution by one interval before iterating
};

template <int NU>
struct SqpResult {
  SolveStatus status = SolveStatus::kNonFiniteInput;
  int iterations = 0;
  double objective = 0.0;        // NLP objective at the returned trajectory
  double step_norm = 0.0;        // max-norm of the last step
  Eigen::Matrix<double, NU, 1> input = Eigen::Matrix<double, NU, 1>::Zero();
};

template <class Problem>
class OcpSolver {
 public:
  using Settings = OcpSettings<Problem>;
  using Model = typename Problem::Model;
  static constexpr int NX = Model::kStates;
  static constexpr int NU = Model::kInputs;
  static constexpr int NP = Model::kParameters;
  static constexpr int NY = Problem::kStageOutputs;
  static constexpr int NYN = Problem::kTerminalOutputs;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Parameters = typename Model::Parameters;
  using StageOutput = Eigen::Matrix<double, NY, 1>;
  using TerminalOutput = Eigen::Matrix<double, NYN, 1>;

  // `settings` must have passed validate() (the NMPC factories check it first).
  OcpSolver(const Model& model, const Settings& settings);

  int horizon() const noexcept { return settings_.horizon; }
  const Settings& settings() const noexcept { return settings_; }

  // Per-node data; k out of range is ignored. Checked for finiteness by prepare/solve_sqp.
  void set_parameters(int k, const Parameters& p) noexcept;              // k = 0..N
  void set_stage_reference(int k, const StageOutput& y_ref) noexcept;    // k = 0..N-1
  void set_terminal_reference(const TerminalOutput& y_ref) noexcept;
  // Arrival cost 0.5 (x_0 - x_prior)' W (x_0 - x_prior), free x_0 only: W = diag(weight)
  // (set_prior), or a full symmetric W such as an inverse covariance (set_full_prior). W is
  // taken as given (the caller keeps it positive semidefinite); a non-finite W makes
  // prepare/solve_sqp_free reject the data (kNonFiniteInput).
  void set_prior(const State& x_prior, const State& weight) noexcept;
  void set_full_prior(const State& x_prior, const Eigen::Matrix<double, NX, NX>& weight) noexcept;

  // The initial guess: x_0 and the rollout of a constant input (clamped to the bounds).
  // Returns kNonFiniteInput (and keeps the old guess) on non-finite data.
  SolveStatus initialize(const State& x0, const Input& u) noexcept;

  SolveStatus prepare(const SolveBudget& budget) noexcept;
  RtiFeedback<NU> feedback(const State& x0, const SolveBudget& budget) noexcept;
  // Full SQP with x_0 = x0 (fixed initial state) from the current trajectory.
  SqpResult<NU> solve_sqp(const State& x0, const SqpSettings& sqp) noexcept;
  // Full SQP with x_0 free (its prior set by set_prior).
  SqpResult<NU> solve_sqp_free(const SqpSettings& sqp) noexcept;

  // The current plan: x_0..x_N and u_0..u_{N-1}.
  std::span<const State> states() const noexcept { return {x_.data(), x_.size()}; }
  std::span<const Input> inputs() const noexcept { return {u_.data(), u_.size() - 1}; }
  std::span<const Parameters> parameters() const noexcept { return {p_.data(), p_.size()}; }
  // The rest of the problem's data as set: references and arrival cost.
  std::span<const StageOutput> stage_references() const noexcept { return {y_ref_.data(), y_ref_.size()}; }
  const TerminalOutput& terminal_reference() const noexcept { return y_ref_terminal_; }
  const State& prior() const noexcept { return prior_; }
  const Eigen::Matrix<double, NX, NX>& prior_weight() const noexcept { return prior_weight_; }
  // The NLP objective at the current trajectory (with its shooting gaps, if any).
  double objective() const noexcept;
  // Max-norm of the shooting gaps F(x_k, u_k, p_k) - x_{k+1} of the current trajectory.
  double max_shooting_gap() const noexcept;
  // The QP of the last linearization (for inspection and tests).
  const OcpQp<NX, NU>& last_qp() const noexcept { return qp_; }
  // The solution of the last QP solved (its iterations and status included).
  const QpSolution<NX, NU>& last_qp_solution() const noexcept { return step_; }

 private:
  bool data_finite() const noexcept;
  void shift() noexcept;
  void linearize() noexcept;
  bool apply_step(const QpSolution<NX, NU>& step) noexcept;
  SqpResult<NU> iterate_sqp(const SqpSettings& sqp) noexcept;

  Settings settings_;
  Rk4Integrator<Model> integrator_;
  std::vector<State> x_;          // k = 0..N
  std::vector<Input> u_;          // k = 0..N (u_N unused, as in qp.hpp)
  std::vector<Parameters> p_;     // k = 0..N
  std::vector<StageOutput> y_ref_;
  TerminalOutput y_ref_terminal_ = TerminalOutput::Zero();
  State prior_ = State::Zero();
  Eigen::Matrix<double, NX, NX> prior_weight_ = Eigen::Matrix<double, NX, NX>::Zero();
  OcpQp<NX, NU> qp_;
  QpSolution<NX, NU> step_;
  RiccatiIpmSolver<NX, NU> qp_solver_;
  bool prepared_ = false;      // a QP is prepared for the next feedback
  bool needs_shift_ = false;   // a feedback was applied since the last preparation
  bool shifted_start_ready_ = false;  // ...and it converged: the next QP may start from its iterate
  SolveStatus prepare_status_ = SolveStatus::kSuccess;
};

}  // namespace hitch::ocp
