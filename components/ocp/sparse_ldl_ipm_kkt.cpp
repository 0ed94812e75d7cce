#include "components/ocp/sparse_ldl_ipm_kkt.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include <amd.h>
extern "C" {
#include <ldl.h>
}

namespace hitch::ocp {
namespace {
// Primal +delta, dual -delta: small enough that one refinement step removes its effect on the
// Newton step, large enough that the zero-weight (yaw) diagonals of Q never give a zero pivot.
constexpr double kKktRegularization = 1e-9;
}  // namespace

template <int NX, int NU>
template <typename Emit>
void SparseLdlKkt<NX, NU>::visit_entries(const OcpQp<NX, NU>* qp, std::span<const VecX> hess_x_diag,
                                         std::span<const VecU> hess_u_diag,
                                         Emit&& emit) const noexcept {
  const bool fixed_x0 = qp != nullptr && qp->initial_state_fixed;
  auto emit_pair = [&emit](int row, int col, double value) {
    emit(row, col, value);
    emit(col, row, value);
  };
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const bool data_x0 = fixed_x0 && k == 0;
    const int xi = x_index(k);
    for (int j = 0; j < NX; ++j) {
      for (int i = 0; i < NX; ++i) {
        double v = 0.0;
        if (data_x0) {
          v = i == j ? 1.0 : 0.0;
        } else if (qp != nullptr) {
          v = qp->stages[kk].Q(i, j) + (i == j ? hess_x_diag[kk][i] + kKktRegularization : 0.0);
        }
        emit(xi + i, xi + j, v);
      }
    }
    if (k == horizon_) break;
    const auto* stage = qp != nullptr ? &qp->stages[kk] : nullptr;
    const int ui = u_index(k);
    const int pk = pi_index(k);
    const int next_xi = x_index(k + 1);
    for (int j = 0; j < NU; ++j) {
      for (int i = 0; i < NU; ++i) {
        const double v = stage != nullptr
                             ? stage->R(i, j) + (i == j ? hess_u_diag[kk][i] + kKktRegularization : 0.0)
                             : 0.0;
        emit(ui + i, ui + j, v);
      }
      for (int i = 0; i < NX; ++i) {
        emit_pair(pk + i, ui + j, stage != nullptr ? stage->B(i, j) : 0.0);
      }
    }
    for (int j = 0; j < NX; ++j) {
      for (int i = 0; i < NU; ++i) {
        emit_pair(ui + i, xi + j, stage != nullptr && !data_x0 ? stage->S(i, j) : 0.0);
      }
      for (int i = 0; i < NX; ++i) {
        emit_pair(pk + i, xi + j, stage != nullptr && !data_x0 ? stage->A(i, j) : 0.0);
      }
    }
    for (int i = 0; i < NX; ++i) {
      emit_pair(pk + i, next_xi + i, -1.0);
      emit(pk + i, pk + i, -kKktRegularization);
    }
  }
}

template <int NX, int NU>
SparseLdlKkt<NX, NU>::SparseLdlKkt(int horizon)
    : horizon_(horizon),
      dimension_(horizon * (2 * NX + NU) + NX),
      primal_dimension_((horizon + 1) * NX + horizon * NU) {
  const auto n = static_cast<std::size_t>(dimension_);
  std::vector<std::pair<int, int>> visited;  // (column, row), in visiting order
  visit_entries(nullptr, {}, {}, [&visited](int row, int col, double) { visited.emplace_back(col, row); });
  std::vector<std::pair<int, int>> sorted = visited;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());

  ap_.assign(n + 1, 0);
  ai_.resize(sorted.size());
  for (std::size_t p = 0; p < sorted.size(); ++p) {
    ++ap_[static_cast<std::size_t>(sorted[p].first) + 1];
    ai_[p] = sorted[p].second;
  }
  std::partial_sum(ap_.begin(), ap_.end(), ap_.begin());
  entry_position_.resize(visited.size());
  for (std::size_t e = 0; e < visited.size(); ++e) {
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), visited[e]);
    entry_position_[e] = static_cast<int>(it - sorted.begin());
  }
  ax_.assign(sorted.size(), 0.0);
  regularization_.assign(n, 0.0);

  perm_.resize(n);
  perm_inv_.resize(n);
  if (amd_order(dimension_, ap_.data(), ai_.data(), perm_.data(), nullptr, nullptr) < AMD_OK) {
    std::iota(perm_.begin(), perm_.end(), 0);  // AMD only fails out of memory: keep natural order
  }
  lp_.assign(n + 1, 0);
  parent_.assign(n, 0);
  lnz_.assign(n, 0);
  flag_.assign(n, 0);
  pattern_.assign(n, 0);
  ldl_symbolic(dimension_, ap_.data(), ai_.data(), lp_.data(), parent_.data(), lnz_.data(),
               flag_.data(), perm_.data(), perm_inv_.data());
  li_.assign(static_cast<std::size_t>(lp_[n]), 0);
  lx_.assign(static_cast<std::size_t>(lp_[n]), 0.0);
  d_.assign(n, 0.0);
  y_.assign(n, 0.0);
  rhs_.assign(n, 0.0);
  solution_.assign(n, 0.0);
  residual_.assign(n, 0.0);
}

template <int NX, int NU>
bool SparseLdlKkt<NX, NU>::factorize(const OcpQp<NX, NU>& qp, std::span<const VecX> hess_x_diag,
                                     std::span<const VecU> hess_u_diag) noexcept {
  std::size_t entry = 0;
  visit_entries(&qp, hess_x_diag, hess_u_diag, [this, &entry](int, int, double value) {
    ax_[static_cast<std::size_t>(entry_position_[entry++])] = value;
  });
  for (int k = 0; k <= horizon_; ++k) {
    const double primal = (k == 0 && qp.initial_state_fixed) ? 0.0 : kKktRegularization;
    for (int i = 0; i < NX; ++i) regularization_[static_cast<std::size_t>(x_index(k) + i)] = primal;
    if (k == horizon_) break;
    for (int i = 0; i < NU; ++i) regularization_[static_cast<std::size_t>(u_index(k) + i)] = kKktRegularization;
    for (int i = 0; i < NX; ++i) regularization_[static_cast<std::size_t>(pi_index(k) + i)] = -kKktRegularization;
  }
  const int rank = ldl_numeric(dimension_, ap_.data(), ai_.data(), ax_.data(), lp_.data(),
                               parent_.data(), lnz_.data(), li_.data(), lx_.data(), d_.data(),
                               y_.data(), pattern_.data(), flag_.data(), perm_.data(), perm_inv_.data());
  if (rank != dimension_) return false;
  // A convex QP's KKT matrix has exactly as many positive pivots as primal unknowns.
  int positive = 0;
  for (const double pivot : d_) {
    if (!std::isfinite(pivot)) return false;
    positive += pivot > 0.0 ? 1 : 0;
  }
  return positive == primal_dimension_;
}

template <int NX, int NU>
void SparseLdlKkt<NX, NU>::solve_in_place(std::vector<double>& rhs_to_solution) noexcept {
  ldl_perm(dimension_, y_.data(), rhs_to_solution.data(), perm_.data());
  ldl_lsolve(dimension_, y_.data(), lp_.data(), li_.data(), lx_.data());
  ldl_dsolve(dimension_, y_.data(), d_.data());
  ldl_ltsolve(dimension_, y_.data(), lp_.data(), li_.data(), lx_.data());
  ldl_permt(dimension_, rhs_to_solution.data(), y_.data(), perm_.data());
}

template <int NX, int NU>
void SparseLdlKkt<NX, NU>::solve(const OcpQp<NX, NU>& qp, std::span<const VecX> grad_x,
                                 std::span<const VecU> grad_u, std::span<const VecX> dyn_residual,
                                 std::span<VecX> dx, std::span<VecU> du, std::span<VecX> dpi) noexcept {
  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const bool data_x0 = k == 0 && qp.initial_state_fixed;
    for (int i = 0; i < NX; ++i) {
      rhs_[static_cast<std::size_t>(x_index(k) + i)] = data_x0 ? 0.0 : -grad_x[kk][i];
    }
    if (k == horizon_) break;
    for (int i = 0; i < NU; ++i) rhs_[static_cast<std::size_t>(u_index(k) + i)] = -grad_u[kk][i];
    for (int i = 0; i < NX; ++i) rhs_[static_cast<std::size_t>(pi_index(k) + i)] = -dyn_residual[kk][i];
  }
  solution_ = rhs_;
  solve_in_place(solution_);

  // One step of iterative refinement against the unregularized matrix K - diag(regularization).
  residual_ = rhs_;
  for (int col = 0; col < dimension_; ++col) {
    const double s = solution_[static_cast<std::size_t>(col)];
    for (int p = ap_[static_cast<std::size_t>(col)]; p < ap_[static_cast<std::size_t>(col) + 1]; ++p) {
      residual_[static_cast<std::size_t>(ai_[static_cast<std::size_t>(p)])] -= ax_[static_cast<std::size_t>(p)] * s;
    }
    residual_[static_cast<std::size_t>(col)] += regularization_[static_cast<std::size_t>(col)] * s;
  }
  solve_in_place(residual_);
  for (std::size_t i = 0; i < solution_.size(); ++i) solution_[i] += residual_[i];

  for (int k = 0; k <= horizon_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    for (int i = 0; i < NX; ++i) dx[kk][i] = solution_[static_cast<std::size_t>(x_index(k) + i)];
    if (k == horizon_) break;
    for (int i = 0; i < NU; ++i) du[kk][i] = solution_[static_cast<std::size_t>(u_index(k) + i)];
    for (int i = 0; i < NX; ++i) dpi[kk][i] = solution_[static_cast<std::size_t>(pi_index(k) + i)];
  }
  du[static_cast<std::size_t>(horizon_)].setZero();
}

template class SparseLdlKkt<6, 2>;
template class SparseLdlKkt<6, 1>;
template class SparseLdlKkt<3, 1>;
template class SparseLdlKkt<9, 2>;

}  // namespace hitch::ocp
