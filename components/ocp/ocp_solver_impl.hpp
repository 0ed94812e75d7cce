#pragma once
// Definitions of OcpSolver (ocp_solver.hpp). Include only where a problem is instantiated
// explicitly (one translation unit per problem, components/nmpc/*.cpp), to compile the
// Eigen-heavy code once.
#include <algorithm>
#include <cmath>

#include "components/ocp/ocp_solver.hpp"

namespace hitch::ocp {

namespace detail {
template <class Vector>
bool finite(const std::vector<Vector>& values, std::size_t count) noexcept {
  for (std::size_t k = 0; k < count; ++k) {
    if (!values[k].allFinite()) return false;
  }
  return true;
}

// Bound offset for the QP in deviation coordinates; absent bounds stay absent.
inline double offset_bound(double bound, double at) noexcept {
  if (bound <= -kInfinity) return -kInfinity;
  if (bound >= kInfinity) return kInfinity;
  return bound - at;
}
}  // namespace detail

template <class Problem>
OcpSolver<Problem>::OcpSolver(const Model& model, const Settings& settings)
    : settings_(settings),
      integrator_(model, settings.interval_s, settings.integrator_substeps),
      x_(static_cast<std::size_t>(settings.horizon) + 1, State::Zero()),
      u_(static_cast<std::size_t>(settings.horizon) + 1, Input::Zero()),
      p_(static_cast<std::size_t>(settings.horizon) + 1, Parameters::Zero()),
      y_ref_(static_cast<std::size_t>(settings.horizon), StageOutput::Zero()),
      qp_(settings.horizon),
      step_(settings.horizon),
      qp_solver_(settings.horizon) {
  for (auto& stage : qp_.stages) {
    stage.slack_linear = settings_.slack_linear;
    stage.slack_quadratic = settings_.slack_quadratic;
  }
  qp_.initial_state_fixed = settings_.initial_state_fixed;
}

template <class Problem>
void OcpSolver<Problem>::set_parameters(int k, const Parameters& p) noexcept {
  if (k >= 0 && k <= settings_.horizon) p_[static_cast<std::size_t>(k)] = p;
}

template <class Problem>
void OcpSolver<Problem>::set_stage_reference(int k, const StageOutput& y_ref) noexcept {
  if (k >= 0 && k < settings_.horizon) y_ref_[static_cast<std::size_t>(k)] = y_ref;
}

template <class Problem>
void OcpSolver<Problem>::set_terminal_reference(const TerminalOutput& y_ref) noexcept {
  y_ref_terminal_ = y_ref;
}

template <class Problem>
void OcpSolver<Problem>::set_prior(const State& x_prior, const State& weight) noexcept {
  prior_ = x_prior;
  prior_weight_ = weight.asDiagonal();
}

template <class Problem>
void OcpSolver<Problem>::set_full_prior(const State& x_prior, const Eigen::Matrix<double, NX, NX>& weight) noexcept {
  prior_ = x_prior;
  prior_weight_ = weight;
}

template <class Problem>
SolveStatus OcpSolver<Problem>::initialize(const State& x0, const Input& u) noexcept {
  if (!x0.allFinite() || !u.allFinite() || !detail::finite(p_, p_.size())) return SolveStatus::kNonFiniteInput;
  const Input clamped = u.cwiseMax(settings_.input_lower).cwiseMin(settings_.input_upper);
  x_[0] = x0;
  for (int k = 0; k < settings_.horizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    u_[i] = clamped;
    x_[i + 1] = integrator_.step(x_[i], clamped, p_[i]);
  }
  u_.back().setZero();
  prepared_ = false;
  needs_shift_ = false;
  shifted_start_ready_ = false;
  return SolveStatus::kSuccess;
}

template <class Problem>
bool OcpSolver<Problem>::data_finite() const noexcept {
  if (!detail::finite(p_, p_.size()) || !detail::finite(y_ref_, y_ref_.size()) || !y_ref_terminal_.allFinite()) {
    return false;
  }
  return settings_.initial_state_fixed || (prior_.allFinite() && prior_weight_.allFinite());
}

template <class Problem>
void OcpSolver<Problem>::shift() noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  const State x_end = integrator_.step(x_[n], u_[n - 1], p_[n]);
  for (std::size_t k = 0; k < n; ++k) x_[k] = x_[k + 1];
  x_[n] = x_end;
  for (std::size_t k = 0; k + 1 < n; ++k) u_[k] = u_[k + 1];
}

template <class Problem>
void OcpSolver<Problem>::linearize() noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  StageOutput y;
  Eigen::Matrix<double, NY, NX> y_x;
  Eigen::Matrix<double, NY, NU> y_u;
  for (std::size_t k = 0; k <= n; ++k) {
    QpStage<NX, NU>& stage = qp_.stages[k];
    stage.Q.setZero();
    stage.S.setZero();
    stage.R.setZero();
    stage.q.setZero();
    stage.r.setZero();
    if (k < n) {
      State x_next;
      integrator_.step_with_sensitivities(x_[k], u_[k], p_[k], x_next, stage.A, stage.B);
      stage.b = x_next - x_[k + 1];  // the shooting gap
      Problem::stage_output(x_[k], u_[k], p_[k], y, y_x, y_u);
      add_gauss_newton_stage<NX, NU, NY>(y - y_ref_[k], y_x, y_u, settings_.stage_weight, stage);
      for (int i = 0; i < NU; ++i) {
        stage.lbu(i) = detail::offset_bound(settings_.input_lower(i), u_[k](i));
        stage.ubu(i) = detail::offset_bound(settings_.input_upper(i), u_[k](i));
      }
    } else {
      TerminalOutput y_n;
      Eigen::Matrix<double, NYN, NX> y_n_x;
      Problem::terminal_output(x_[k], p_[k], y_n, y_n_x);
      add_gauss_newton_terminal<NX, NU, NYN>(y_n - y_ref_terminal_, y_n_x, settings_.terminal_weight, stage);
    }
    const bool bounded = k > 0 || !settings_.initial_state_fixed;  // a fixed x_0 needs no bound
    for (int i = 0; i < NX; ++i) {
      stage.lbx(i) = bounded ? detail::offset_bound(settings_.state_lower(i), x_[k](i)) : -kInfinity;
      stage.ubx(i) = bounded ? detail::offset_bound(settings_.state_upper(i), x_[k](i)) : kInfinity;
    }
  }
  qp_.initial_state_fixed = settings_.initial_state_fixed;
  qp_.initial_state.setZero();
  if (!settings_.initial_state_fixed) {
    // Arrival cost 0.5 |x_0 - prior|^2_W, exact in the QP (it is quadratic).
    qp_.stages[0].Q += prior_weight_;
    qp_.stages[0].q.noalias() += prior_weight_ * (x_[0] - prior_);
  }
}

template <class Problem>
bool OcpSolver<Problem>::apply_step(const QpSolution<NX, NU>& step) noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  for (std::size_t k = 0; k <= n; ++k) {
    if (!step.x[k].allFinite() || (k < n && !step.u[k].allFinite())) return false;
  }
  for (std::size_t k = 0; k <= n; ++k) x_[k] += step.x[k];
  // An interior-point iterate stopped early may sit marginally outside a bound: clamp.
  for (std::size_t k = 0; k < n; ++k) {
    u_[k] = (u_[k] + step.u[k]).cwiseMax(settings_.input_lower).cwiseMin(settings_.input_upper);
  }
  return true;
}

template <class Problem>
SolveStatus OcpSolver<Problem>::prepare(const SolveBudget& budget) noexcept {
  prepared_ = false;
  if (!data_finite()) return SolveStatus::kNonFiniteInput;
  const bool shifted_start = needs_shift_ && shifted_start_ready_ && settings_.initial_state_fixed;
  shifted_start_ready_ = false;
  if (needs_shift_) {
    shift();
    needs_shift_ = false;
  }
  linearize();
  const SolveStatus status =
      shifted_start ? qp_solver_.solve_shifted(qp_, step_, budget) : qp_solver_.solve(qp_, step_, budget);
  if (status == SolveStatus::kNonFiniteInput || status == SolveStatus::kInfeasible) return status;
  if (settings_.initial_state_fixed && !qp_solver_.prepare_resolve()) return SolveStatus::kNonFiniteResult;
  prepared_ = true;
  prepare_status_ = status;
  return status;
}

template <class Problem>
auto OcpSolver<Problem>::feedback(const State& x0, const SolveBudget& budget) noexcept -> RtiFeedback<NU> {
  RtiFeedback<NU> out;
  out.input = u_[0];
  needs_shift_ = true;  // one sample has passed, whatever happens below
  if (!x0.allFinite()) {
    out.status = SolveStatus::kNonFiniteInput;
    return out;
  }
  if (!prepared_) {
    needs_shift_ = false;  // preparing now, for this sample
    const SolveStatus prepared = prepare(budget);
    needs_shift_ = true;
    if (!prepared_) {
      out.status = prepared;
      return out;
    }
  }
  prepared_ = false;
  out.status = settings_.initial_state_fixed
                   ? qp_solver_.resolve_with_initial_state(x0 - x_[0], step_, budget)
                   : prepare_status_;
  out.qp_iterations = step_.iterations;
  if (out.status == SolveStatus::kNonFiniteInput || out.status == SolveStatus::kInfeasible) return out;
  if (!apply_step(step_)) {
    out.status = SolveStatus::kNonFiniteResult;
    return out;
  }
  shifted_start_ready_ = out.status == SolveStatus::kSuccess;
  out.input = u_[0];
  return out;
}

template <class Problem>
auto OcpSolver<Problem>::iterate_sqp(const SqpSettings& sqp) noexcept -> SqpResult<NU> {
  SqpResult<NU> result;
  prepared_ = false;
  needs_shift_ = false;
  shifted_start_ready_ = false;
  result.status = SolveStatus::kMaxIterations;
  for (int iteration = 1; iteration <= sqp.max_iterations; ++iteration) {
    linearize();
    const SolveStatus qp_status = qp_solver_.solve(qp_, step_, sqp.qp_budget);
    result.iterations = iteration;
    if (qp_status == SolveStatus::kNonFiniteInput || qp_status == SolveStatus::kInfeasible) {
      result.status = qp_status;
      break;
    }
    double step_norm = 0.0;
    for (std::size_t k = 0; k < step_.x.size(); ++k) {
      step_norm = std::max(step_norm, step_.x[k].cwiseAbs().maxCoeff());
      if (k + 1 < step_.x.size()) step_norm = std::max(step_norm, step_.u[k].cwiseAbs().maxCoeff());
    }
    if (!apply_step(step_)) {
      result.status = SolveStatus::kNonFiniteResult;
      break;
    }
    result.step_norm = step_norm;
    if (step_norm <= sqp.step_tolerance) {
      result.status = qp_status;  // converged, as accurately as the last QP was solved
      break;
    }
    if (sqp.qp_budget.clock != nullptr && sqp.qp_budget.clock->now_ns() >= sqp.qp_budget.deadline_ns) {
      result.status = SolveStatus::kTimeout;
      break;
    }
  }
  result.objective = objective();
  result.input = u_[0];
  return result;
}

template <class Problem>
auto OcpSolver<Problem>::solve_sqp(const State& x0, const SqpSettings& sqp) noexcept -> SqpResult<NU> {
  if (!settings_.initial_state_fixed || !x0.allFinite() || !data_finite()) {
    SqpResult<NU> rejected;
    rejected.input = u_[0];
    rejected.objective = objective();
    return rejected;
  }
  if (sqp.shift_first) shift();
  x_[0] = x0;
  return iterate_sqp(sqp);
}

template <class Problem>
auto OcpSolver<Problem>::solve_sqp_free(const SqpSettings& sqp) noexcept -> SqpResult<NU> {
  if (settings_.initial_state_fixed || !data_finite()) {
    SqpResult<NU> rejected;
    rejected.input = u_[0];
    rejected.objective = objective();
    return rejected;
  }
  if (sqp.shift_first) shift();
  return iterate_sqp(sqp);
}

template <class Problem>
double OcpSolver<Problem>::objective() const noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  StageOutput y;
  Eigen::Matrix<double, NY, NX> y_x;
  Eigen::Matrix<double, NY, NU> y_u;
  double value = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    Problem::stage_output(x_[k], u_[k], p_[k], y, y_x, y_u);
    value += nls_value<NY>(y - y_ref_[k], settings_.stage_weight);
  }
  TerminalOutput y_n;
  Eigen::Matrix<double, NYN, NX> y_n_x;
  Problem::terminal_output(x_[n], p_[n], y_n, y_n_x);
  value += nls_value<NYN>(y_n - y_ref_terminal_, settings_.terminal_weight);
  if (!settings_.initial_state_fixed) {
    const State d = x_[0] - prior_;
    value += 0.5 * d.dot(prior_weight_ * d);
  }
  for (std::size_t k = settings_.initial_state_fixed ? 1 : 0; k <= n; ++k) {
    value += soft_bound_penalty<NX>(x_[k], settings_.state_lower, settings_.state_upper, settings_.slack_linear,
                                    settings_.slack_quadratic);
  }
  return value;
}

template <class Problem>
double OcpSolver<Problem>::max_shooting_gap() const noexcept {
  double gap = 0.0;
  for (std::size_t k = 0; k + 1 < x_.size(); ++k) {
    gap = std::max(gap, (integrator_.step(x_[k], u_[k], p_[k]) - x_[k + 1]).cwiseAbs().maxCoeff());
  }
  return gap;
}

}  // namespace hitch::ocp
