#pragma once
// Test problems for the QP backends and an independent check of a solution's KKT conditions
// (written from qp.hpp's problem statement, not from the solver's internals).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>

#include "components/ocp/qp.hpp"

namespace hitch::ocp::test {

// A random convex OCP QP: joint stage Hessian G G' + 0.1 I, mildly unstable dynamics, input
// bounds that bind on part of the horizon, a few absent bounds, optional soft state bounds.
template <int NX, int NU>
OcpQp<NX, NU> random_qp(int horizon, unsigned seed, bool with_state_bounds) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto random_matrix = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = uniform(rng);
  };
  OcpQp<NX, NU> qp(horizon);
  for (int k = 0; k <= horizon; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    Eigen::Matrix<double, NX + NU, NX + NU> g;
    random_matrix(g);
    Eigen::Matrix<double, NX + NU, NX + NU> h = 0.3 * g * g.transpose();
    h.diagonal().array() += 0.1;
    s.Q = h.template topLeftCorner<NX, NX>();
    s.S = h.template bottomLeftCorner<NU, NX>();
    s.R = h.template bottomRightCorner<NU, NU>();
    random_matrix(s.q);
    random_matrix(s.r);
    random_matrix(s.A);
    s.A = Eigen::Matrix<double, NX, NX>::Identity() + 0.2 * s.A;
    random_matrix(s.B);
    random_matrix(s.b);
    s.b *= 0.1;
    for (int j = 0; j < NU; ++j) {
      s.lbu[j] = -0.2 - 0.3 * std::abs(uniform(rng));
      s.ubu[j] = 0.2 + 0.3 * std::abs(uniform(rng));
    }
    if (k % 3 == 1) s.lbu[0] = -kInfinity;
    if (k % 4 == 2) s.ubu[NU - 1] = std::numeric_limits<double>::infinity();
    if (with_state_bounds && k > 0) {
      s.lbx[0] = -0.3;
      s.ubx[NX - 1] = 0.4;
      s.slack_linear.setConstant(1.0);
      s.slack_quadratic.setConstant(10.0);
    }
  }
  random_matrix(qp.initial_state);
  return qp;
}

struct KktViolation {
  double stationarity = 0.0;
  double dynamics = 0.0;
  double primal = 0.0;           // bound violations
  double complementarity = 0.0;  // max |lam * gap|
  double dual_sign = 0.0;        // max of -lam over all multipliers
  double max() const {
    return std::max({stationarity, dynamics, primal, complementarity, dual_sign});
  }
};

inline bool present(double bound) { return std::abs(bound) < kInfinity; }

// With L = f + sum pi_k'(A x_k + B u_k + b_k - x_{k+1}) - sum lam c(z), the multipliers of the
// soft slacks' own bounds are lam_sl = Z sl + z - lam_lbx (and likewise for su).
template <int NX, int NU>
KktViolation kkt_violation(const OcpQp<NX, NU>& qp, const QpSolution<NX, NU>& sol) {
  KktViolation v;
  const int n = qp.horizon();
  auto upd = [](double& slot, double value) { slot = std::max(slot, std::abs(value)); };
  for (int k = 0; k <= n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& s = qp.stages[kk];
    const auto& x = sol.x[kk];
    Eigen::Matrix<double, NX, 1> gx = s.Q * x + s.q - sol.lam_lbx[kk] + sol.lam_ubx[kk];
    if (k < n) {
      const auto& u = sol.u[kk];
      gx += s.S.transpose() * u + s.A.transpose() * sol.pi[kk];
      const Eigen::Matrix<double, NU, 1> gu =
          s.R * u + s.S * x + s.r + s.B.transpose() * sol.pi[kk] - sol.lam_lbu[kk] + sol.lam_ubu[kk];
      for (int j = 0; j < NU; ++j) upd(v.stationarity, gu[j]);
      const Eigen::Matrix<double, NX, 1> d = s.A * x + s.B * u + s.b - sol.x[kk + 1];
      for (int j = 0; j < NX; ++j) upd(v.dynamics, d[j]);
      for (int j = 0; j < NU; ++j) {
        const double gap_l = present(s.lbu[j]) ? u[j] - s.lbu[j] : 1.0;
        const double gap_u = present(s.ubu[j]) ? s.ubu[j] - u[j] : 1.0;
        v.primal = std::max({v.primal, -gap_l, -gap_u});
        upd(v.complementarity, sol.lam_lbu[kk][j] * gap_l);
        upd(v.complementarity, sol.lam_ubu[kk][j] * gap_u);
        v.dual_sign = std::max({v.dual_sign, -sol.lam_lbu[kk][j], -sol.lam_ubu[kk][j]});
        if (!present(s.lbu[j])) upd(v.complementarity, sol.lam_lbu[kk][j]);
        if (!present(s.ubu[j])) upd(v.complementarity, sol.lam_ubu[kk][j]);
      }
    }
    if (k > 0) gx -= sol.pi[kk - 1];
    if (k > 0 || !qp.initial_state_fixed) {
      for (int j = 0; j < NX; ++j) upd(v.stationarity, gx[j]);
    } else {
      for (int j = 0; j < NX; ++j) upd(v.primal, x[j] - qp.initial_state[j]);
    }
    for (int j = 0; j < NX; ++j) {
      const double sl = sol.slack_lower[kk][j];
      const double su = sol.slack_upper[kk][j];
      const double gap_l = present(s.lbx[j]) ? x[j] + sl - s.lbx[j] : 1.0;
      const double gap_u = present(s.ubx[j]) ? s.ubx[j] + su - x[j] : 1.0;
      const double lam_sl = s.slack_quadratic[j] * sl + s.slack_linear[j] - sol.lam_lbx[kk][j];
      const double lam_su = s.slack_quadratic[j] * su + s.slack_linear[j] - sol.lam_ubx[kk][j];
      v.primal = std::max({v.primal, -gap_l, -gap_u, -sl, -su});
      upd(v.complementarity, sol.lam_lbx[kk][j] * gap_l);
      upd(v.complementarity, sol.lam_ubx[kk][j] * gap_u);
      v.dual_sign = std::max({v.dual_sign, -sol.lam_lbx[kk][j], -sol.lam_ubx[kk][j]});
      if (present(s.lbx[j])) {
        upd(v.complementarity, lam_sl * sl);
        v.dual_sign = std::max(v.dual_sign, -lam_sl);
      } else {
        upd(v.complementarity, sl);
        upd(v.complementarity, sol.lam_lbx[kk][j]);
      }
      if (present(s.ubx[j])) {
        upd(v.complementarity, lam_su * su);
        v.dual_sign = std::max(v.dual_sign, -lam_su);
      } else {
        upd(v.complementarity, su);
        upd(v.complementarity, sol.lam_ubx[kk][j]);
      }
    }
  }
  return v;
}

// The objective of qp.hpp evaluated at a solution, penalties included.
template <int NX, int NU>
double objective_at(const OcpQp<NX, NU>& qp, const QpSolution<NX, NU>& sol) {
  double f = 0.0;
  for (int k = 0; k <= qp.horizon(); ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& s = qp.stages[kk];
    const auto& x = sol.x[kk];
    f += 0.5 * x.dot(s.Q * x) + s.q.dot(x);
    if (k < qp.horizon()) {
      const auto& u = sol.u[kk];
      f += u.dot(s.S * x) + 0.5 * u.dot(s.R * u) + s.r.dot(u);
    }
    for (int j = 0; j < NX; ++j) {
      for (const double slack : {sol.slack_lower[kk][j], sol.slack_upper[kk][j]}) {
        f += s.slack_linear[j] * slack + 0.5 * s.slack_quadratic[j] * slack * slack;
      }
    }
  }
  return f;
}

// Largest difference over the primal solution (states, inputs, slacks): absolute.
template <int NX, int NU>
double max_primal_difference(const QpSolution<NX, NU>& a, const QpSolution<NX, NU>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    d = std::max(d, (a.x[k] - b.x[k]).cwiseAbs().maxCoeff());
    d = std::max(d, (a.u[k] - b.u[k]).cwiseAbs().maxCoeff());
    d = std::max(d, (a.slack_lower[k] - b.slack_lower[k]).cwiseAbs().maxCoeff());
    d = std::max(d, (a.slack_upper[k] - b.slack_upper[k]).cwiseAbs().maxCoeff());
  }
  return d;
}

// Largest difference over the multipliers, relative to max(1, |multiplier|): soft-bound
// multipliers sit near the slack penalty (1e2 here), so an absolute 1e-8 on them would ask
// for 1e-10 relative accuracy, beyond what a 1e-10 complementarity tolerance delivers.
template <int NX, int NU>
double max_dual_difference(const QpSolution<NX, NU>& a, const QpSolution<NX, NU>& b) {
  double d = 0.0;
  const auto rel = [](const auto& p, const auto& q) {
    return ((p - q).array().abs() / p.array().abs().max(1.0)).maxCoeff();
  };
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    d = std::max(d, rel(a.lam_lbu[k], b.lam_lbu[k]));
    d = std::max(d, rel(a.lam_ubu[k], b.lam_ubu[k]));
    d = std::max(d, rel(a.lam_lbx[k], b.lam_lbx[k]));
    d = std::max(d, rel(a.lam_ubx[k], b.lam_ubx[k]));
    if (k < a.pi.size()) d = std::max(d, rel(a.pi[k], b.pi[k]));
  }
  return d;
}

// Both measures at once, for comparisons where either kind of difference matters.
template <int NX, int NU>
double max_difference(const QpSolution<NX, NU>& a, const QpSolution<NX, NU>& b) {
  return std::max(max_primal_difference(a, b), max_dual_difference(a, b));
}

}  // namespace hitch::ocp::test
