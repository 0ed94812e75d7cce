#include "tests/ipopt_reference/centralized_nlp.hpp"

#include <cassert>

#include "components/ocp/rk4.hpp"
#include "tests/ipopt_reference/multiple_shooting_tnlp.hpp"

namespace hitch::ipopt_reference {
namespace {

using Integrator = ocp::Rk4Integrator<Model>;

double stage_cost(const CentralizedNlp& nlp, int k, const State& x, const Input& u) {
  const State dx = x - nlp.state_reference[static_cast<std::size_t>(k)];
  const Input du = u - nlp.input_reference[static_cast<std::size_t>(k)];
  return 0.5 * dx.cwiseProduct(nlp.state_weight).dot(dx) + 0.5 * du.cwiseProduct(nlp.input_weight).dot(du);
}

double terminal_cost(const CentralizedNlp& nlp, const State& x) {
  const State dx = x - nlp.state_reference[static_cast<std::size_t>(nlp.horizon)];
  return 0.5 * dx.cwiseProduct(nlp.terminal_weight).dot(dx);
}

// The cost is diagonal: per interval the lower triangle of (x_k, u_k)'s block, then x_N's
// diagonal.
class CentralizedTnlp : public MultipleShootingTnlp<Integrator> {
 public:
  CentralizedTnlp(const CentralizedNlp& nlp, IpoptSolution& out)
      : MultipleShootingTnlp(Integrator(Model{}, nlp.interval_s, nlp.integrator_substeps), nlp.horizon,
                             nlp.parameters, out),
        nlp_(nlp) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    shooting_sizes(n, m, nnz_jac_g);
    nnz_h_lag = horizon() * (kNz * (kNz + 1) / 2) + kNx;
    index_style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    for (int i = 0; i < kNx; ++i) x_l[i] = x_u[i] = nlp_.initial_state(i);
    for (int k = 0; k < horizon(); ++k) {
      for (int j = 0; j < kNu; ++j) {
        x_l[kNz * k + kNx + j] = nlp_.input_lower(j);
        x_u[kNz * k + kNx + j] = nlp_.input_upper(j);
      }
    }
    for (Index i = 0; i < m; ++i) g_l[i] = g_u[i] = 0.0;
    return true;
  }

  // Start from the initial state held and the input references rolled out: feasible, as hitch's
  // cold start is.
  bool get_starting_point(Index, bool init_x, Number* w, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    assert(init_x && !init_z && !init_lambda);
    (void)init_x;
    (void)init_z;
    (void)init_lambda;
    std::vector<Input> inputs;
    for (const Input& u : nlp_.input_reference) inputs.push_back(u.cwiseMax(nlp_.input_lower).cwiseMin(nlp_.input_upper));
    write_rollout(nlp_.initial_state, inputs, w);
    return true;
  }

  bool eval_f(Index, const Number* w, bool, Number& obj_value) override {
    double cost = 0.0;
    for (int k = 0; k < horizon(); ++k) cost += stage_cost(nlp_, k, state(w, k), input(w, k));
    obj_value = cost + terminal_cost(nlp_, state(w, horizon()));
    return true;
  }

  bool eval_grad_f(Index, const Number* w, bool, Number* grad_f) override {
    for (int k = 0; k < horizon(); ++k) {
      const auto ks = static_cast<std::size_t>(k);
      Eigen::Map<State>(grad_f + kNz * k) = nlp_.state_weight.cwiseProduct(state(w, k) - nlp_.state_reference[ks]);
      Eigen::Map<Input>(grad_f + kNz * k + kNx) = nlp_.input_weight.cwiseProduct(input(w, k) - nlp_.input_reference[ks]);
    }
    Eigen::Map<State>(grad_f + kNz * horizon()) =
        nlp_.terminal_weight.cwiseProduct(state(w, horizon()) - nlp_.state_reference[static_cast<std::size_t>(horizon())]);
    return true;
  }

  bool eval_h(Index, const Number* w, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* i_row,
              Index* j_col, Number* values) override {
    Index e = 0;
    StageVector cost_diagonal;
    cost_diagonal << nlp_.state_weight, nlp_.input_weight;
    for (int k = 0; k < horizon(); ++k) {
      StageBlock block = StageBlock::Zero();
      if (values != nullptr) {
        block = dynamics_curvature(w, lambda, k);
        block.diagonal() += obj_factor * cost_diagonal;
      }
      write_stage_block(k, block, e, i_row, j_col, values);
    }
    for (int i = 0; i < kNx; ++i) {
      if (values == nullptr) {
        i_row[e] = j_col[e] = kNz * horizon() + i;
      } else {
        values[e] = obj_factor * nlp_.terminal_weight(i);
      }
      ++e;
    }
    return true;
  }

 private:
  const CentralizedNlp& nlp_;
};

}  // namespace

IpoptSolution solve_with_ipopt(const CentralizedNlp& nlp, double tolerance) {
  IpoptSolution solution;
  solve_with_ipopt_into(new CentralizedTnlp(nlp, solution), tolerance, solution, [&](Ipopt::OptionsList& options) {
    options.SetNumericValue("compl_inf_tol", tolerance);
    options.SetStringValue("mu_strategy", "adaptive");
    options.SetNumericValue("bound_relax_factor", 0.0);  // bounds exactly as hitch's QP has them
  });
  return solution;
}

double rollout_cost(const CentralizedNlp& nlp, const std::vector<Input>& u) {
  const Integrator integrator(Model{}, nlp.interval_s, nlp.integrator_substeps);
  State x = nlp.initial_state;
  double cost = 0.0;
  for (int k = 0; k < nlp.horizon; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    cost += stage_cost(nlp, k, x, u[ks]);
    x = integrator.step(x, u[ks], nlp.parameters[ks]);
  }
  return cost + terminal_cost(nlp, x);
}

}  // namespace hitch::ipopt_reference
