#include "components/ocp/ipm_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hitch::ocp {
namespace {
// The step stops short of t = 0, lam = 0 by this fraction of the way. It caps how much one
// iteration can shrink the pair that blocks the step: at 0.995 only by 200 times, so that the
// NMPCs' shifted starts, whose active pairs need about 1e4 times, take two iterations more than
// their Newton steps need (5 against 3 per preparation on the paper scenario). That close an
// approach needs the centring floor below: without it the random QPs with soft state bounds
// drive pairs to 1e-20, and their Newton matrix no longer factorizes.
constexpr double kFractionToBoundary = 0.9999;
// The corrector's centring target is at least this fraction of the tolerance: once the pairs
// are below it, driving them further only grows lam / t, the Newton matrix's conditioning, and
// the stationarity residual then stalls above a tight tolerance.
constexpr double kMinCentringFraction = 1e-2;
constexpr double kInitialSlackFloor = 1.0;     // cold start: t = max(c(z), floor)
constexpr double kInitialComplementarity = 1.0;  // cold start: lam = this / t
constexpr double kMinStepLength = 1e-12;
// Warm start when the active set changed: a converged iterate has t or lam ~ 0 on every
// inequality, from where a changed x_0 leaves no room to move (the step collapses). Lifting
// both to this floor recentres it, a few iterations from the tolerance.
constexpr double kWarmStartFloor = 1e-3;
// Shifted start of the next preparation (see solve_shifted): t >= this floor and
// t lam >= its square. A floor on the product rather than on lam keeps the inactive bounds'
// pairs (t large) as small as the active ones': with lam floored at 2e-2 an inactive pair at
// t = 5 would start as the largest complementarity, 0.1, one iteration more to reduce. Lower
// floors start the pairs that stay active nearer their end but leave those that change too
// little room (the lane change's saturating steering: 1e-3 costs 1.2 iterations per sample
// more).
constexpr double kShiftedStartFloor = 2e-2;
// Feedback re-solve: full steps with the kept factorization. t or lam that cross zero by less
// than kActiveSetChange are a bound keeping its status (clamped to a fraction of the
// tolerance); a larger crossing means the active set changed.
constexpr double kTangentialClampFraction = 1e-2;
constexpr double kActiveSetChange = 1e-6;
constexpr int kMaxTangentialSteps = 3;
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

bool absent(double bound) noexcept { return std::abs(bound) >= kInfinity; }

// Zero when every coefficient is finite, NaN otherwise.
template <typename Derived>
double zero_sum(const Eigen::DenseBase<Derived>& m) noexcept {
  return (m.derived().array() * 0.0).sum();
}

template <typename Derived>
double max_abs(const Eigen::DenseBase<Derived>& v) noexcept {
  return v.size() == 0 ? 0.0 : v.derived().cwiseAbs().maxCoeff();
}
}  // namespace

template <int NX, int NU>
double IpmCore<NX, NU>::Residuals::max() const noexcept {
  return std::max(std::max(stationarity, dynamics), std::max(inequality, max_complementarity));
}

template <int NX, int NU>
IpmCore<NX, NU>::IpmCore(int horizon) : horizon_(horizon) {
  const auto stages = static_cast<std::size_t>(horizon) + 1;
  const auto links = static_cast<std::size_t>(horizon);
  for (auto* v : {&x_, &sl_, &su_, &res_x_, &res_sl_, &res_su_, &inv_diag_sl_, &inv_diag_su_,
                  &grad_sl_, &grad_su_, &hess_x_diag_, &grad_x_, &dx_, &dsl_, &dsu_}) {
    v->assign(stages, VecX::Zero());
  }
  for (auto* v : {&pi_, &res_dyn_, &dpi_, &saved_pi_}) v->assign(links, VecX::Zero());
  for (auto* v : {&saved_x_, &saved_sl_, &saved_su_}) v->assign(stages, VecX::Zero());
  saved_u_.assign(stages, VecU::Zero());
  saved_t_.assign(stages, IneqArray::Zero());
  saved_lam_.assign(stages, IneqArray::Zero());
  for (auto* v : {&u_, &res_u_, &hess_u_diag_, &grad_u_, &du_}) v->assign(stages, VecU::Zero());
  for (auto* v : {&t_, &lam_, &mask_, &offset_, &res_ineq_, &weight_, &rho_, &dt_, &dlam_,
                  &dt_aff_, &dlam_aff_}) {
    v->assign(stages, IneqArray::Zero());
  }
  state_bounded_.assign(stages, 1);
}

template <int NX, int NU>
SolveStatus IpmCore<NX, NU>::check_input(const OcpQp<NX, NU>& qp,
                                         const QpSolution<NX, NU>& solution) const noexcept {
  const auto stages = static_cast<std::size_t>(horizon_) + 1;
  if (qp.horizon() != horizon_ || solution.x.size() != stages || solution.u.size() != stages ||
      solution.pi.size() != stages - 1 || solution.lam_lbu.size() != stages ||
      solution.lam_ubu.size() != stages || solution.lam_lbx.size() != stages ||
      solution.lam_ubx.size() != stages || solution.slack_lower.size() != stages ||
      solution.slack_upper.size() != stages) {
    return SolveStatus::kNonFiniteInput;  // a problem of another shape is not solvable input
  }
  if (qp.initial_state_fixed && !qp.initial_state.allFinite()) return SolveStatus::kNonFiniteInput;
  // One pass over each stage's data: the sum of every coefficient times zero is zero exactly
  // when all are finite (inf * 0 and NaN * 0 are NaN), a branch-free reduction where
  // allFinite() is a test per matrix. Bounds may be infinite (absent): only NaN is rejected.
  double non_finite = 0.0;
  bool bound_nan = false;
  bool infeasible = false;
  for (int k = 0; k <= horizon_; ++k) {
    const auto& s = qp.stages[static_cast<std::size_t>(k)];
    non_finite += zero_sum(s.Q) + zero_sum(s.q) + zero_sum(s.slack_linear) + zero_sum(s.slack_quadratic);
    bound_nan = bound_nan || s.lbx.hasNaN() || s.ubx.hasNaN();
    if (k == horizon_) break;
    non_finite += zero_sum(s.R) + zero_sum(s.S) + zero_sum(s.r) + zero_sum(s.A) + zero_sum(s.B) + zero_sum(s.b);
    bound_nan = bound_nan || s.lbu.hasNaN() || s.ubu.hasNaN();
    infeasible = infeasible || (s.lbu.array() > s.ubu.array()).any();
  }
  if (non_finite != 0.0 || bound_nan) return SolveStatus::kNonFiniteInput;
  return infeasible ? SolveStatus::kInfeasible : SolveStatus::kSuccess;
}

template <int NX, int NU>
void IpmCore<NX, NU>::set_masks(const OcpQp<NX, NU>& qp) noexcept {
  present_inequalities_ = 0;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& s = qp.stages[kk];
    IneqArray& mask = mask_[kk];
    IneqArray& offset = offset_[kk];
    mask.setZero();
    offset.setZero();
    for (int j = 0; j < NU && k < horizon_; ++j) {
      if (!absent(s.lbu[j])) { mask[j] = 1.0; offset[j] = s.lbu[j]; }
      if (!absent(s.ubu[j])) { mask[NU + j] = 1.0; offset[NU + j] = -s.ubu[j]; }
    }
    for (int j = 0; j < NX; ++j) {
      if (!absent(s.lbx[j])) {
        mask[2 * NU + j] = mask[2 * NU + 2 * NX + j] = 1.0;
        offset[2 * NU + j] = s.lbx[j];
      }
      if (!absent(s.ubx[j])) {
        mask[2 * NU + NX + j] = mask[2 * NU + 3 * NX + j] = 1.0;
        offset[2 * NU + NX + j] = -s.ubx[j];
      }
    }
    present_inequalities_ += static_cast<int>(mask.sum());
    const bool bounded = mask.template tail<4 * NX>().any();
    const bool was_bounded = state_bounded_[kk] != 0;
    state_bounded_[kk] = bounded ? 1 : 0;
    if (!bounded && was_bounded) {
      // Never written while the stage stays unbounded: zero once, when it becomes unbounded,
      // so that full-width reads (the feedback's active-set check, the solution) see absent rows.
      for (auto* v : {&res_sl_, &res_su_, &inv_diag_sl_, &inv_diag_su_, &grad_sl_, &grad_su_, &hess_x_diag_,
                      &dsl_, &dsu_}) {
        (*v)[kk].setZero();
      }
      for (auto* v : {&res_ineq_, &weight_, &rho_, &dt_, &dlam_, &dt_aff_, &dlam_aff_}) (*v)[kk].setZero();
      // The state rows of an unbounded stage hold t = 1, lam = 0 (absent), as a cold start
      // leaves them: the head-only updates (with_rows) never write them again.
      t_[kk].template tail<4 * NX>().setOnes();
      lam_[kk].template tail<4 * NX>().setZero();
    }
  }
}

template <int NX, int NU>
typename IpmCore<NX, NU>::IneqArray IpmCore<NX, NU>::constraint_product(
    int k, const VecX& dx, const VecU& du, const VecX& dsl, const VecX& dsu) const noexcept {
  IneqArray g;
  if (k < horizon_) {
    g.template segment<NU>(0) = du.array();
    g.template segment<NU>(NU) = -du.array();
  } else {
    g.template head<2 * NU>().setZero();
  }
  g.template segment<NX>(2 * NU) = dx.array() + dsl.array();
  g.template segment<NX>(2 * NU + NX) = dsu.array() - dx.array();
  g.template segment<NX>(2 * NU + 2 * NX) = dsl.array();
  g.template segment<NX>(2 * NU + 3 * NX) = dsu.array();
  return g;
}

template <int NX, int NU>
template <int M>
Eigen::Array<double, M, 1> IpmCore<NX, NU>::constraint_rows(int k, const VecX& dx, const VecU& du, const VecX& dsl,
                                                            const VecX& dsu) const noexcept {
  if constexpr (M == kStageInequalities) {
    return constraint_product(k, dx, du, dsl, dsu);
  } else {
    static_assert(M == 2 * NU);
    Eigen::Array<double, M, 1> g;
    if (k < horizon_) {
      g.template head<NU>() = du.array();
      g.template tail<NU>() = -du.array();
    } else {
      g.setZero();
    }
    return g;
  }
}

template <int NX, int NU>
void IpmCore<NX, NU>::cold_start(const OcpQp<NX, NU>& qp) noexcept {
  residuals_at_iterate_ = false;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    x_[kk].setZero();
    u_[kk].setZero();
    sl_[kk].setZero();
    su_[kk].setZero();
    if (k < horizon_) pi_[kk].setZero();
  }
  if (qp.initial_state_fixed) x_[0] = qp.initial_state;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const IneqArray c = constraint_product(k, x_[kk], u_[kk], sl_[kk], su_[kk]) - offset_[kk];
    const IneqArray& mask = mask_[kk];
    t_[kk] = (mask > 0.0).select(c.max(kInitialSlackFloor), 1.0);
    lam_[kk] = mask * (kInitialComplementarity / t_[kk]);
  }
}

template <int NX, int NU>
bool IpmCore<NX, NU>::shifted_start(const OcpQp<NX, NU>& qp) noexcept {
  residuals_at_iterate_ = false;
  double sum = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (k + 1 < horizon_) pi_[kk] = pi_[kk + 1];
    sum += pi_[kk].sum();
    sum += with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      lam_[kk].template head<M>() = lam_[kk + 1].template head<M>();
      return lam_[kk].template head<M>().sum();
    });
  }
  if (!std::isfinite(sum)) return false;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    x_[kk].setZero();
    u_[kk].setZero();
    sl_[kk].setZero();
    su_[kk].setZero();
  }
  if (qp.initial_state_fixed) x_[0] = qp.initial_state;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      const Eigen::Array<double, M, 1> c =
          constraint_rows<M>(k, x_[kk], u_[kk], sl_[kk], su_[kk]) - offset_[kk].template head<M>();
      const auto present = mask_[kk].template head<M>() > 0.0;
      const Eigen::Array<double, M, 1> t = c.max(kShiftedStartFloor);
      t_[kk].template head<M>() = present.select(t, 1.0);
      lam_[kk].template head<M>() =
          present.select(lam_[kk].template head<M>().max(kShiftedStartFloor * kShiftedStartFloor / t), 0.0);
    });
  }
  return true;
}

template <int NX, int NU>
void IpmCore<NX, NU>::stage_residuals(int k, Residuals& res) noexcept {
  const OcpQp<NX, NU>& qp = *qp_;
  const auto kk = static_cast<std::size_t>(k);
  const auto& s = qp.stages[kk];
  const IneqArray& lam = lam_[kk];
  const IneqArray& mask = mask_[kk];
  const bool bounded = state_bounded_[kk] != 0;
  VecX& rx = res_x_[kk];
  rx = s.q;
  rx.noalias() += s.Q * x_[kk];
  if (bounded) rx.array() -= lam.template segment<NX>(2 * NU) - lam.template segment<NX>(2 * NU + NX);
  if (k < horizon_) {
    rx.noalias() += s.S.transpose() * u_[kk];
    rx.noalias() += s.A.transpose() * pi_[kk];
    VecU& ru = res_u_[kk];
    ru = s.r;
    ru.noalias() += s.R * u_[kk];
    ru.noalias() += s.S * x_[kk];
    ru.noalias() += s.B.transpose() * pi_[kk];
    ru.array() -= lam.template segment<NU>(0) - lam.template segment<NU>(NU);
    res.stationarity = std::max(res.stationarity, max_abs(ru));
    VecX& rd = res_dyn_[kk];
    rd = s.b - x_[kk + 1];
    rd.noalias() += s.A * x_[kk];
    rd.noalias() += s.B * u_[kk];
    res.dynamics = std::max(res.dynamics, max_abs(rd));
  } else {
    res_u_[kk].setZero();
  }
  if (k > 0) rx -= pi_[kk - 1];
  if (k > 0 || !qp.initial_state_fixed) res.stationarity = std::max(res.stationarity, max_abs(rx));

  if (bounded) {
    const auto mask_l = mask.template segment<NX>(2 * NU);
    const auto mask_u = mask.template segment<NX>(2 * NU + NX);
    res_sl_[kk] = (mask_l * (s.slack_quadratic.array() * sl_[kk].array() + s.slack_linear.array() -
                             lam.template segment<NX>(2 * NU) -
                             lam.template segment<NX>(2 * NU + 2 * NX))).matrix();
    res_su_[kk] = (mask_u * (s.slack_quadratic.array() * su_[kk].array() + s.slack_linear.array() -
                             lam.template segment<NX>(2 * NU + NX) -
                             lam.template segment<NX>(2 * NU + 3 * NX))).matrix();
    res.stationarity = std::max(res.stationarity, std::max(max_abs(res_sl_[kk]), max_abs(res_su_[kk])));
  }

  with_rows(kk, [&](auto rows) {
    constexpr int M = decltype(rows)::value;
    const auto m = mask.template head<M>();
    auto ri = res_ineq_[kk].template head<M>();
    ri = m * (constraint_rows<M>(k, x_[kk], u_[kk], sl_[kk], su_[kk]) - offset_[kk].template head<M>() -
              t_[kk].template head<M>());
    res.inequality = std::max(res.inequality, max_abs(ri));
    const Eigen::Array<double, M, 1> products = m * t_[kk].template head<M>() * lam.template head<M>();
    res.complementarity_sum += products.sum();
    res.max_complementarity = std::max(res.max_complementarity, products.maxCoeff());
  });
}

template <int NX, int NU>
typename IpmCore<NX, NU>::Residuals IpmCore<NX, NU>::with_first_stage(const Residuals& first,
                                                                      const Residuals& rest) const noexcept {
  Residuals res = rest;
  res.stationarity = std::max(first.stationarity, rest.stationarity);
  res.dynamics = std::max(first.dynamics, rest.dynamics);
  res.inequality = std::max(first.inequality, rest.inequality);
  res.complementarity =
      present_inequalities_ > 0 ? res.complementarity_sum / present_inequalities_ : 0.0;
  return res;
}

template <int NX, int NU>
typename IpmCore<NX, NU>::Residuals IpmCore<NX, NU>::compute_residuals() noexcept {
  // Stage 0 apart: a new x_0 (the feedback) changes only its residuals. The complementarity
  // sums run over the stages in order, stage 0 first, as one sum.
  Residuals first;
  stage_residuals(0, first);
  Residuals rest;
  rest.complementarity_sum = first.complementarity_sum;
  rest.max_complementarity = first.max_complementarity;
  for (int k = 1; k <= horizon_; ++k) stage_residuals(k, rest);
  later_stage_residuals_ = rest;
  residuals_at_iterate_ = true;
  return with_first_stage(first, rest);
}

template <int NX, int NU>
typename IpmCore<NX, NU>::Residuals IpmCore<NX, NU>::residuals_after_initial_state_change() noexcept {
  // Stage 0's t and lam are unchanged: its complementarity is in later_stage_residuals_.
  Residuals first;
  stage_residuals(0, first);
  return with_first_stage(first, later_stage_residuals_);
}

template <int NX, int NU>
void IpmCore<NX, NU>::compute_hessian_diagonals() noexcept {
  const OcpQp<NX, NU>& qp = *qp_;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& s = qp.stages[kk];
    with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      weight_[kk].template head<M>() =
          mask_[kk].template head<M>() * lam_[kk].template head<M>() / t_[kk].template head<M>();
    });
    const IneqArray& w = weight_[kk];
    hess_u_diag_[kk] = (w.template segment<NU>(0) + w.template segment<NU>(NU)).matrix();
    if (state_bounded_[kk] == 0) continue;  // hess_x_diag and inv_diag stay zero (set_masks)
    const auto z = s.slack_quadratic.array();
    const auto w_lbx = w.template segment<NX>(2 * NU);
    const auto w_ubx = w.template segment<NX>(2 * NU + NX);
    const auto w_sl = w.template segment<NX>(2 * NU + 2 * NX);
    const auto w_su = w.template segment<NX>(2 * NU + 3 * NX);
    const auto mask_l = mask_[kk].template segment<NX>(2 * NU);
    const auto mask_u = mask_[kk].template segment<NX>(2 * NU + NX);
    // Eliminating the slack of a soft bound leaves w (Z + w_s) / (Z + w + w_s) on x's
    // diagonal: the Schur complement, written without cancellation.
    inv_diag_sl_[kk] = (mask_l > 0.0).select(1.0 / (z + w_lbx + w_sl), 0.0).matrix();
    inv_diag_su_[kk] = (mask_u > 0.0).select(1.0 / (z + w_ubx + w_su), 0.0).matrix();
    hess_x_diag_[kk] = (w_lbx * (z + w_sl) * inv_diag_sl_[kk].array() +
                        w_ubx * (z + w_su) * inv_diag_su_[kk].array()).matrix();
  }
}

template <int NX, int NU>
void IpmCore<NX, NU>::compute_gradients(bool corrector, double sigma_mu) noexcept {
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      const auto t = t_[kk].template head<M>();
      const auto lam = lam_[kk].template head<M>();
      Eigen::Array<double, M, 1> complementarity = t * lam;
      if (corrector) {
        complementarity += dt_aff_[kk].template head<M>() * dlam_aff_[kk].template head<M>() - sigma_mu;
      }
      rho_[kk].template head<M>() =
          mask_[kk].template head<M>() * (lam * res_ineq_[kk].template head<M>() + complementarity) / t;
    });
    const IneqArray& rho = rho_[kk];
    const IneqArray& w = weight_[kk];
    grad_u_[kk] = res_u_[kk];
    if (k < horizon_) {
      grad_u_[kk].array() += rho.template segment<NU>(0) - rho.template segment<NU>(NU);
    }
    if (state_bounded_[kk] == 0) {
      grad_x_[kk] = res_x_[kk];
      continue;
    }
    grad_sl_[kk] = res_sl_[kk] + (rho.template segment<NX>(2 * NU) +
                                  rho.template segment<NX>(2 * NU + 2 * NX)).matrix();
    grad_su_[kk] = res_su_[kk] + (rho.template segment<NX>(2 * NU + NX) +
                                  rho.template segment<NX>(2 * NU + 3 * NX)).matrix();
    grad_x_[kk] = res_x_[kk];
    grad_x_[kk].array() += rho.template segment<NX>(2 * NU) - rho.template segment<NX>(2 * NU + NX) -
                           w.template segment<NX>(2 * NU) * grad_sl_[kk].array() * inv_diag_sl_[kk].array() +
                           w.template segment<NX>(2 * NU + NX) * grad_su_[kk].array() * inv_diag_su_[kk].array();
  }
}

template <int NX, int NU>
typename IpmCore<NX, NU>::StepSummary IpmCore<NX, NU>::recover_step() noexcept {
  // One pass: the slack and inequality parts of the step, the longest step that keeps t and
  // lam non-negative, and the step's finiteness (a sum of every component, NaN or inf when
  // one is).
  double alpha = kUnbounded;
  double sum = 0.0;
  double slope = 0.0;
  double curvature = 0.0;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const IneqArray& w = weight_[kk];
    sum += dx_[kk].sum() + du_[kk].sum();
    if (k < horizon_) sum += dpi_[kk].sum();
    if (state_bounded_[kk] != 0) {
      dsl_[kk] = (-(grad_sl_[kk].array() + w.template segment<NX>(2 * NU) * dx_[kk].array()) *
                  inv_diag_sl_[kk].array()).matrix();
      dsu_[kk] = (-(grad_su_[kk].array() - w.template segment<NX>(2 * NU + NX) * dx_[kk].array()) *
                  inv_diag_su_[kk].array()).matrix();
      sum += dsl_[kk].sum() + dsu_[kk].sum();
    }
    with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      const auto m = mask_[kk].template head<M>();
      const Eigen::Array<double, M, 1> g = constraint_rows<M>(k, dx_[kk], du_[kk], dsl_[kk], dsu_[kk]);
      auto dt = dt_[kk].template head<M>();
      auto dlam = dlam_[kk].template head<M>();
      dt = m * (g + res_ineq_[kk].template head<M>());
      dlam = m * (-rho_[kk].template head<M>() - w.template head<M>() * g);
      sum += dt.sum() + dlam.sum();
      const auto t = t_[kk].template head<M>();
      const auto lam = lam_[kk].template head<M>();
      slope += (t * dlam + lam * dt).sum();
      curvature += (dt * dlam).sum();
      alpha = std::min(alpha, (dt < 0.0).select(-t_[kk].template head<M>() / dt, kUnbounded).minCoeff());
      alpha = std::min(alpha, (dlam < 0.0).select(-lam_[kk].template head<M>() / dlam, kUnbounded).minCoeff());
    });
  }
  return {alpha, std::isfinite(sum), slope, curvature};
}

template <int NX, int NU>
void IpmCore<NX, NU>::take_step(double alpha) noexcept {
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    x_[kk] += alpha * dx_[kk];
    u_[kk] += alpha * du_[kk];
    if (state_bounded_[kk] != 0) {
      sl_[kk] += alpha * dsl_[kk];
      su_[kk] += alpha * dsu_[kk];
    }
    with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      t_[kk].template head<M>() += alpha * dt_[kk].template head<M>();
      lam_[kk].template head<M>() += alpha * dlam_[kk].template head<M>();
    });
    if (k < horizon_) pi_[kk] += alpha * dpi_[kk];
  }
  factorization_at_iterate_ = false;
  residuals_at_iterate_ = false;
}

template <int NX, int NU>
SolveStatus IpmCore<NX, NU>::iterate(const SolveBudget& budget, IpmNewtonSolver<NX, NU>& newton,
                                     QpSolution<NX, NU>& solution, int iterations) noexcept {
  const OcpQp<NX, NU>& qp = *qp_;
  const double m = present_inequalities_;
  SolveStatus status = SolveStatus::kSuccess;
  // The residuals are recomputed at every iterate: the linear rows' would follow from the
  // step length ((1 - alpha) times the last), but without the correction each Newton step
  // makes to the previous one's rounding and regularization the method stops with them
  // near the tolerance instead of near rounding, and an SQP on top converges slower.
  Residuals res;
  for (;;) {
    res = compute_residuals();
    if (!std::isfinite(res.max())) { status = SolveStatus::kNonFiniteResult; break; }
    if (res.max() <= budget.tolerance) { status = SolveStatus::kSuccess; break; }
    if (iterations >= budget.max_iterations) { status = SolveStatus::kMaxIterations; break; }
    if (iterations > 0 && budget.clock != nullptr && budget.clock->now_ns() >= budget.deadline_ns) {
      status = SolveStatus::kTimeout;
      break;
    }
    if (!factorization_at_iterate_) {
      compute_hessian_diagonals();
      if (!newton.factorize(qp, hess_x_diag_, hess_u_diag_)) {
        status = SolveStatus::kNonFiniteResult;
        break;
      }
    }
    // Predictor (affine scaling) step, then Mehrotra's centred corrector on one factorization.
    compute_gradients(false, 0.0);
    newton.solve(qp, grad_x_, grad_u_, res_dyn_, dx_, du_, dpi_);
    StepSummary step = recover_step();
    double alpha = 1.0;
    if (m > 0) {
      const double alpha_affine = std::min(1.0, step.max_step);
      // sum (t + a dt) .* (lam + a dlam), expanded in a.
      const double mu_affine = (res.complementarity_sum + alpha_affine * step.complementarity_slope +
                                alpha_affine * alpha_affine * step.complementarity_curvature) / m;
      const double mu = res.complementarity;
      const double ratio = mu > 0.0 ? std::clamp(mu_affine / mu, 0.0, 1.0) : 0.0;
      const double sigma = ratio * ratio * ratio;
      dt_aff_.swap(dt_);
      dlam_aff_.swap(dlam_);
      compute_gradients(true, std::max(sigma * mu, kMinCentringFraction * budget.tolerance));
      newton.solve(qp, grad_x_, grad_u_, res_dyn_, dx_, du_, dpi_);
      step = recover_step();
      alpha = std::min(1.0, kFractionToBoundary * step.max_step);
    }
    if (!step.finite || !std::isfinite(alpha)) { status = SolveStatus::kNonFiniteResult; break; }
    if (alpha < kMinStepLength) { status = SolveStatus::kMinStep; break; }
    take_step(alpha);
    ++iterations;
  }
  write_solution(solution, status, iterations, res);
  return status;
}

template <int NX, int NU>
double IpmCore<NX, NU>::objective() const noexcept {
  const OcpQp<NX, NU>& qp = *qp_;
  double f = 0.0;
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& s = qp.stages[kk];
    const VecX& x = x_[kk];
    f += 0.5 * x.dot(s.Q * x) + s.q.dot(x);
    if (k < horizon_) {
      const VecU& u = u_[kk];
      f += u.dot(s.S * x) + 0.5 * u.dot(s.R * u) + s.r.dot(u);
    }
    if (state_bounded_[kk] == 0) continue;  // no slack, no penalty
    const auto sl = mask_[kk].template segment<NX>(2 * NU) * sl_[kk].array();
    const auto su = mask_[kk].template segment<NX>(2 * NU + NX) * su_[kk].array();
    f += (s.slack_linear.array() * (sl + su) +
          0.5 * s.slack_quadratic.array() * (sl * sl + su * su)).sum();
  }
  return f;
}

template <int NX, int NU>
void IpmCore<NX, NU>::write_solution(QpSolution<NX, NU>& solution, SolveStatus status,
                                     int iterations, const Residuals& residuals) const noexcept {
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    solution.x[kk] = x_[kk];
    solution.u[kk] = k < horizon_ ? u_[kk] : VecU::Zero();
    if (k < horizon_) solution.pi[kk] = pi_[kk];
    const auto lam_u = mask_[kk].template head<2 * NU>() * lam_[kk].template head<2 * NU>();
    solution.lam_lbu[kk] = lam_u.template head<NU>().matrix();
    solution.lam_ubu[kk] = lam_u.template tail<NU>().matrix();
    if (state_bounded_[kk] == 0) {
      solution.lam_lbx[kk].setZero();
      solution.lam_ubx[kk].setZero();
      solution.slack_lower[kk].setZero();
      solution.slack_upper[kk].setZero();
      continue;
    }
    const IneqArray lam = mask_[kk] * lam_[kk];
    solution.lam_lbx[kk] = lam.template segment<NX>(2 * NU).matrix();
    solution.lam_ubx[kk] = lam.template segment<NX>(2 * NU + NX).matrix();
    solution.slack_lower[kk] = (mask_[kk].template segment<NX>(2 * NU) * sl_[kk].array()).matrix();
    solution.slack_upper[kk] = (mask_[kk].template segment<NX>(2 * NU + NX) * su_[kk].array()).matrix();
  }
  solution.objective = objective();
  solution.iterations = iterations;
  solution.kkt_residual = residuals.max();
  solution.status = status;
}

template <int NX, int NU>
SolveStatus IpmCore<NX, NU>::solve(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                                   const SolveBudget& budget,
                                   IpmNewtonSolver<NX, NU>& newton) noexcept {
  const SolveStatus input_status = check_input(qp, solution);
  if (input_status != SolveStatus::kSuccess) return input_status;
  qp_ = &qp;
  set_masks(qp);
  cold_start(qp);
  have_iterate_ = true;
  factorization_at_iterate_ = false;
  return iterate(budget, newton, solution, 0);
}

template <int NX, int NU>
SolveStatus IpmCore<NX, NU>::solve_shifted(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                                           const SolveBudget& budget, IpmNewtonSolver<NX, NU>& newton) noexcept {
  const SolveStatus input_status = check_input(qp, solution);
  if (input_status != SolveStatus::kSuccess) return input_status;
  const bool warm = have_iterate_;
  qp_ = &qp;
  set_masks(qp);
  if (!warm || !shifted_start(qp)) cold_start(qp);
  have_iterate_ = true;
  factorization_at_iterate_ = false;
  return iterate(budget, newton, solution, 0);
}

template <int NX, int NU>
void IpmCore<NX, NU>::clamp_away_from_zero(double floor) noexcept {
  residuals_at_iterate_ = false;
  for (std::size_t kk = 0; kk < t_.size(); ++kk) {
    with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      const auto present = mask_[kk].template head<M>() > 0.0;
      t_[kk].template head<M>() = present.select(t_[kk].template head<M>().max(floor), 1.0);
      lam_[kk].template head<M>() = present.select(lam_[kk].template head<M>().max(floor), 0.0);
    });
  }
}

template <int NX, int NU>
void IpmCore<NX, NU>::recentre_for_warm_start() noexcept {
  clamp_away_from_zero(kWarmStartFloor);
}

template <int NX, int NU>
bool IpmCore<NX, NU>::prepare_resolve(IpmNewtonSolver<NX, NU>& newton) noexcept {
  if (!have_iterate_) return false;
  if (factorization_at_iterate_) return true;
  compute_hessian_diagonals();
  factorization_at_iterate_ = newton.factorize(*qp_, hess_x_diag_, hess_u_diag_);
  return factorization_at_iterate_;
}

template <int NX, int NU>
bool IpmCore<NX, NU>::tangential_step(const SolveBudget& budget, IpmNewtonSolver<NX, NU>& newton) noexcept {
  // At a converged iterate lam/t is huge on the active bounds and ~0 on the others, so the
  // kept Newton matrix is that of the QP with its active set as equalities: a full step
  // solves the new QP (linear in x_0) as long as that active set still holds.
  compute_gradients(false, 0.0);
  newton.solve(*qp_, grad_x_, grad_u_, res_dyn_, dx_, du_, dpi_);
  if (!recover_step().finite) return false;
  for (std::size_t kk = 0; kk < t_.size(); ++kk) {
    const bool changed = with_rows(kk, [&](auto rows) {
      constexpr int M = decltype(rows)::value;
      return ((t_[kk].template head<M>() + dt_[kk].template head<M>()) < -kActiveSetChange).any() ||
             ((lam_[kk].template head<M>() + dlam_[kk].template head<M>()) < -kActiveSetChange).any();
    });
    if (changed) return false;
  }
  take_step(1.0);
  clamp_away_from_zero(kTangentialClampFraction * budget.tolerance);
  return true;
}

template <int NX, int NU>
void IpmCore<NX, NU>::save_iterate() noexcept {
  saved_x_ = x_;
  saved_u_ = u_;
  saved_pi_ = pi_;
  saved_sl_ = sl_;
  saved_su_ = su_;
  saved_t_ = t_;
  saved_lam_ = lam_;
}

template <int NX, int NU>
void IpmCore<NX, NU>::restore_iterate() noexcept {
  const VecX initial_state = x_[0];
  x_ = saved_x_;
  u_ = saved_u_;
  pi_ = saved_pi_;
  sl_ = saved_sl_;
  su_ = saved_su_;
  t_ = saved_t_;
  lam_ = saved_lam_;
  x_[0] = initial_state;
  residuals_at_iterate_ = false;
}

template <int NX, int NU>
SolveStatus IpmCore<NX, NU>::resolve_with_initial_state(const VecX& initial_state,
                                                        QpSolution<NX, NU>& solution,
                                                        const SolveBudget& budget,
                                                        IpmNewtonSolver<NX, NU>& newton) noexcept {
  const auto stages = static_cast<std::size_t>(horizon_) + 1;
  if (!have_iterate_ || !qp_->initial_state_fixed || !initial_state.allFinite() ||
      solution.x.size() != stages || solution.u.size() != stages || solution.pi.size() != stages - 1 ||
      solution.lam_lbu.size() != stages || solution.lam_ubu.size() != stages ||
      solution.lam_lbx.size() != stages || solution.lam_ubx.size() != stages ||
      solution.slack_lower.size() != stages || solution.slack_upper.size() != stages) {
    return SolveStatus::kNonFiniteInput;
  }
  x_[0] = initial_state;  // the Newton matrix does not depend on x_0: a kept factorization stays valid
  int iterations = 0;
  if (factorization_at_iterate_) {
    save_iterate();
    // At the kept iterate only stage 0's residuals depend on x_0.
    Residuals res = residuals_at_iterate_ ? residuals_after_initial_state_change() : compute_residuals();
    for (;;) {
      if (iterations > 0) res = compute_residuals();
      if (std::isfinite(res.max()) && res.max() <= budget.tolerance) {
        write_solution(solution, SolveStatus::kSuccess, iterations, res);
        return SolveStatus::kSuccess;
      }
      if (iterations >= kMaxTangentialSteps || iterations >= budget.max_iterations ||
          (iterations > 0 && budget.clock != nullptr && budget.clock->now_ns() >= budget.deadline_ns) ||
          !tangential_step(budget, newton)) {
        break;
      }
      ++iterations;
    }
    restore_iterate();  // the active set changed: interior point iterations from the kept iterate
  }
  recentre_for_warm_start();
  factorization_at_iterate_ = false;
  return iterate(budget, newton, solution, iterations);
}

template class IpmCore<6, 2>;
template class IpmCore<6, 1>;
template class IpmCore<3, 1>;
template class IpmCore<9, 2>;

}  // namespace hitch::ocp
