#include "tests/ipopt_reference/nmhe_nlp.hpp"

#include <cassert>

#include "components/ocp/rk4.hpp"
#include "tests/ipopt_reference/multiple_shooting_tnlp.hpp"

namespace hitch::ipopt_reference {
namespace nmhe_window {
namespace {

using nmhe::NmheProblem;
using State = NmheNlp::State;
using Input = NmheNlp::Input;
using StageIntegrator = ocp::Rk4Integrator<nmhe::NmheModel, false>;

constexpr int kNy = NmheProblem::kStageOutputs;
constexpr int kNyN = NmheProblem::kTerminalOutputs;

// Lower triangles: per interval the block of (x_k, u_k), then x_N's. The cost's Hessian is
// exact and constant (outputs linear in x and u; the prior on x_0).
class NmheTnlp : public MultipleShootingTnlp<StageIntegrator> {
 public:
  NmheTnlp(const NmheNlp& nlp, NmheIpoptSolution& out)
      : MultipleShootingTnlp(StageIntegrator(nlp.model, nlp.interval_s, nlp.integrator_substeps), nlp.horizon,
                             nlp.parameters, out),
        nlp_(nlp) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    shooting_sizes(n, m, nnz_jac_g);
    nnz_h_lag = horizon() * (kNz * (kNz + 1) / 2) + kNx * (kNx + 1) / 2;
    index_style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    for (Index i = 0; i < m; ++i) g_l[i] = g_u[i] = 0.0;
    return true;
  }

  // The prior rolled out with the start inputs: feasible, not the estimator's trajectory.
  bool get_starting_point(Index, bool init_x, Number* w, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    assert(init_x && !init_z && !init_lambda);
    (void)init_x;
    (void)init_z;
    (void)init_lambda;
    write_rollout(nlp_.prior, nlp_.start_inputs, w);
    return true;
  }

  bool eval_f(Index, const Number* w, bool, Number& obj_value) override {
    const State d = state(w, 0) - nlp_.prior;
    double cost = 0.5 * d.dot(nlp_.prior_weight * d);
    for (int k = 0; k < horizon(); ++k) cost += 0.5 * stage_residual(w, k).r.squaredNorm();
    obj_value = cost + 0.5 * terminal_residual(w).r.squaredNorm();
    return true;
  }

  bool eval_grad_f(Index n, const Number* w, bool, Number* grad_f) override {
    for (Index i = 0; i < n; ++i) grad_f[i] = 0.0;
    Eigen::Map<State> prior_gradient(grad_f);
    prior_gradient = nlp_.prior_weight * (state(w, 0) - nlp_.prior);
    for (int k = 0; k < horizon(); ++k) {
      const StageResidual s = stage_residual(w, k);
      Eigen::Map<StageVector>(grad_f + kNz * k) += s.jacobian.transpose() * s.r;
    }
    const TerminalResidual t = terminal_residual(w);
    Eigen::Map<State>(grad_f + kNz * horizon()) += t.jacobian.transpose() * t.r;
    return true;
  }

  bool eval_h(Index, const Number* w, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* i_row,
              Index* j_col, Number* values) override {
    Index e = 0;
    for (int k = 0; k < horizon(); ++k) {
      StageBlock block = StageBlock::Zero();
      if (values != nullptr) {
        const StageResidual s = stage_residual(w, k);
        block = dynamics_curvature(w, lambda, k) + obj_factor * s.jacobian.transpose() * s.jacobian;
        if (k == 0) block.topLeftCorner<kNx, kNx>() += obj_factor * nlp_.prior_weight;
      }
      write_stage_block(k, block, e, i_row, j_col, values);
    }
    Eigen::Matrix<double, kNx, kNx> terminal = Eigen::Matrix<double, kNx, kNx>::Zero();
    if (values != nullptr) {
      const TerminalResidual t = terminal_residual(w);
      terminal = obj_factor * t.jacobian.transpose() * t.jacobian;
    }
    for (int r = 0; r < kNx; ++r) {
      for (int c = 0; c <= r; ++c) {
        if (values == nullptr) {
          i_row[e] = kNz * horizon() + r;
          j_col[e] = kNz * horizon() + c;
        } else {
          values[e] = terminal(r, c);
        }
        ++e;
      }
    }
    return true;
  }

 private:
  struct StageResidual {
    Eigen::Matrix<double, kNy, 1> r;  // W^(1/2) (y - yr)
    Eigen::Matrix<double, kNy, kNz> jacobian;
  };
  struct TerminalResidual {
    Eigen::Matrix<double, kNyN, 1> r;  // WN^(1/2) (y_N - yr_N)
    Eigen::Matrix<double, kNyN, kNx> jacobian;
  };

  StageResidual stage_residual(const Number* w, int k) const {
    const auto ks = static_cast<std::size_t>(k);
    Eigen::Matrix<double, kNy, 1> y;
    Eigen::Matrix<double, kNy, kNx> y_x;
    Eigen::Matrix<double, kNy, kNu> y_u;
    NmheProblem::stage_output(state(w, k), input(w, k), parameters(k), y, y_x, y_u);
    const Eigen::Matrix<double, kNy, 1> root = nlp_.stage_weight.cwiseSqrt();
    StageResidual s;
    s.r = root.cwiseProduct(y - nlp_.stage_reference[ks]);
    s.jacobian << root.asDiagonal() * y_x, root.asDiagonal() * y_u;
    return s;
  }

  TerminalResidual terminal_residual(const Number* w) const {
    Eigen::Matrix<double, kNyN, 1> y;
    Eigen::Matrix<double, kNyN, kNx> y_x;
    NmheProblem::terminal_output(state(w, horizon()), parameters(horizon()), y, y_x);
    const Eigen::Matrix<double, kNyN, 1> root = nlp_.terminal_weight.cwiseSqrt();
    return {root.cwiseProduct(y - nlp_.terminal_reference), root.asDiagonal() * y_x};
  }

  const NmheNlp& nlp_;
};

}  // namespace
}  // namespace nmhe_window

NmheIpoptSolution solve_nmhe_with_ipopt(const NmheNlp& nlp, double tolerance) {
  NmheIpoptSolution solution;
  solve_with_ipopt_into(new nmhe_window::NmheTnlp(nlp, solution), tolerance, solution, [](Ipopt::OptionsList&) {});
  return solution;
}

}  // namespace hitch::ipopt_reference
