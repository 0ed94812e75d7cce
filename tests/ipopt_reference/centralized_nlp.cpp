#include "tests/ipopt_reference/centralized_nlp.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <cassert>

#include "components/ocp/rk4.hpp"

namespace hitch::ipopt_reference {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Integrator = ocp::Rk4Integrator<Model>;
using StageJacobian = Eigen::Matrix<double, 6, 8>;
using Stage8 = Eigen::Matrix<double, 8, 1>;

constexpr int kNx = 6;
constexpr int kNu = 2;
constexpr int kNz = kNx + kNu;            // one interval's variables (x_k, u_k)
constexpr int kStageHessianEntries = kNz * (kNz + 1) / 2;
constexpr double kHessianStep = 1e-5;

double stage_cost(const CentralizedNlp& nlp, int k, const State& x, const Input& u) {
  const State dx = x - nlp.state_reference[static_cast<std::size_t>(k)];
  const Input du = u - nlp.input_reference[static_cast<std::size_t>(k)];
  return 0.5 * dx.cwiseProduct(nlp.state_weight).dot(dx) + 0.5 * du.cwiseProduct(nlp.input_weight).dot(du);
}

double terminal_cost(const CentralizedNlp& nlp, const State& x) {
  const State dx = x - nlp.state_reference[static_cast<std::size_t>(nlp.horizon)];
  return 0.5 * dx.cwiseProduct(nlp.terminal_weight).dot(dx);
}

// Variables: z_k = (x_k, u_k) for k = 0..N-1 at offset 8k, then x_N at 8N.
class CentralizedTnlp : public Ipopt::TNLP {
 public:
  CentralizedTnlp(const CentralizedNlp& nlp, IpoptSolution& out)
      : nlp_(nlp), integrator_(Model{}, nlp.interval_s, nlp.integrator_substeps), out_(out) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    const int N = nlp_.horizon;
    n = kNz * N + kNx;
    m = kNx * N;
    nnz_jac_g = N * (kNx * kNz + kNx);
    nnz_h_lag = N * kStageHessianEntries + kNx;
    index_style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    for (int i = 0; i < kNx; ++i) x_l[i] = x_u[i] = nlp_.initial_state(i);
    for (int k = 0; k < nlp_.horizon; ++k) {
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
    State x = nlp_.initial_state;
    for (int k = 0; k < nlp_.horizon; ++k) {
      const Input u = nlp_.input_reference[static_cast<std::size_t>(k)].cwiseMax(nlp_.input_lower).cwiseMin(nlp_.input_upper);
      Eigen::Map<State>(w + kNz * k) = x;
      Eigen::Map<Input>(w + kNz * k + kNx) = u;
      x = integrator_.step(x, u, nlp_.parameters[static_cast<std::size_t>(k)]);
    }
    Eigen::Map<State>(w + kNz * nlp_.horizon) = x;
    return true;
  }

  bool eval_f(Index, const Number* w, bool, Number& obj_value) override {
    double cost = 0.0;
    for (int k = 0; k < nlp_.horizon; ++k) cost += stage_cost(nlp_, k, state(w, k), input(w, k));
    obj_value = cost + terminal_cost(nlp_, state(w, nlp_.horizon));
    return true;
  }

  bool eval_grad_f(Index, const Number* w, bool, Number* grad_f) override {
    for (int k = 0; k < nlp_.horizon; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      Eigen::Map<State>(grad_f + kNz * k) = nlp_.state_weight.cwiseProduct(state(w, k) - nlp_.state_reference[ks]);
      Eigen::Map<Input>(grad_f + kNz * k + kNx) = nlp_.input_weight.cwiseProduct(input(w, k) - nlp_.input_reference[ks]);
    }
    Eigen::Map<State>(grad_f + kNz * nlp_.horizon) =
        nlp_.terminal_weight.cwiseProduct(state(w, nlp_.horizon) - nlp_.state_reference[static_cast<std::size_t>(nlp_.horizon)]);
    return true;
  }

  bool eval_g(Index, const Number* w, bool, Index, Number* g) override {
    for (int k = 0; k < nlp_.horizon; ++k) {
      Eigen::Map<State>(g + kNx * k) =
          state(w, k + 1) - integrator_.step(state(w, k), input(w, k), nlp_.parameters[static_cast<std::size_t>(k)]);
    }
    return true;
  }

  // Row-major per interval: the dense -[A B] block, then +I on x_{k+1}.
  bool eval_jac_g(Index, const Number* w, bool, Index, Index, Index* i_row, Index* j_col, Number* values) override {
    Index e = 0;
    for (int k = 0; k < nlp_.horizon; ++k) {
      if (values == nullptr) {
        for (int r = 0; r < kNx; ++r) {
          for (int c = 0; c < kNz; ++c) {
            i_row[e] = kNx * k + r;
            j_col[e++] = kNz * k + c;
          }
          i_row[e] = kNx * k + r;
          j_col[e++] = kNz * (k + 1) + r;
        }
      } else {
        const StageJacobian jac = stage_jacobian(w, k, Stage8::Zero());
        for (int r = 0; r < kNx; ++r) {
          for (int c = 0; c < kNz; ++c) values[e++] = -jac(r, c);
          values[e++] = 1.0;
        }
      }
    }
    return true;
  }

  bool eval_h(Index, const Number* w, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* i_row,
              Index* j_col, Number* values) override {
    Index e = 0;
    for (int k = 0; k < nlp_.horizon; ++k) {
      if (values == nullptr) {
        for (int r = 0; r < kNz; ++r) {
          for (int c = 0; c <= r; ++c) {
            i_row[e] = kNz * k + r;
            j_col[e++] = kNz * k + c;
          }
        }
        continue;
      }
      const Eigen::Map<const State> multiplier(lambda + kNx * k);
      // Curvature of -lambda' F(z): columns by central differences of the exact -J(z)' lambda.
      Eigen::Matrix<double, kNz, kNz> curvature;
      for (int j = 0; j < kNz; ++j) {
        const Stage8 step = Stage8::Unit(j) * kHessianStep;
        const Stage8 plus = -(stage_jacobian(w, k, step).transpose() * multiplier);
        const Stage8 minus = -(stage_jacobian(w, k, -step).transpose() * multiplier);
        curvature.col(j) = (plus - minus) / (2.0 * kHessianStep);
      }
      curvature = (0.5 * (curvature + curvature.transpose())).eval();
      Stage8 cost_diagonal;
      cost_diagonal << nlp_.state_weight, nlp_.input_weight;
      for (int r = 0; r < kNz; ++r) {
        for (int c = 0; c <= r; ++c) {
          values[e++] = curvature(r, c) + (r == c ? obj_factor * cost_diagonal(r) : 0.0);
        }
      }
    }
    for (int i = 0; i < kNx; ++i) {
      if (values == nullptr) {
        i_row[e] = j_col[e] = kNz * nlp_.horizon + i;
      } else {
        values[e] = obj_factor * nlp_.terminal_weight(i);
      }
      ++e;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* w, const Number*, const Number*, Index, const Number*,
                         const Number*, Number obj_value, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.cost = obj_value;
    out_.x.clear();
    out_.u.clear();
    for (int k = 0; k < nlp_.horizon; ++k) {
      out_.x.push_back(state(w, k));
      out_.u.push_back(input(w, k));
    }
    out_.x.push_back(state(w, nlp_.horizon));
  }

 private:
  static State state(const Number* w, int k) { return Eigen::Map<const State>(w + kNz * k); }
  static Input input(const Number* w, int k) { return Eigen::Map<const Input>(w + kNz * k + kNx); }

  // d F / d (x_k, u_k) at z_k + offset.
  StageJacobian stage_jacobian(const Number* w, int k, const Stage8& offset) const {
    const State x = state(w, k) + offset.head<kNx>();
    const Input u = input(w, k) + offset.tail<kNu>();
    State next;
    Integrator::StateJacobian a;
    Integrator::InputJacobian b;
    integrator_.step_with_sensitivities(x, u, nlp_.parameters[static_cast<std::size_t>(k)], next, a, b);
    StageJacobian jac;
    jac << a, b;
    return jac;
  }

  const CentralizedNlp& nlp_;
  Integrator integrator_;
  IpoptSolution& out_;
};

}  // namespace

IpoptSolution solve_with_ipopt(const CentralizedNlp& nlp, double tolerance) {
  IpoptSolution solution;
  Ipopt::SmartPtr<Ipopt::TNLP> problem = new CentralizedTnlp(nlp, solution);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", tolerance);
  app->Options()->SetNumericValue("dual_inf_tol", tolerance);
  app->Options()->SetNumericValue("compl_inf_tol", tolerance);
  app->Options()->SetIntegerValue("max_iter", 500);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);  // bounds exactly as hitch's QP has them
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    solution.status = "IPOPT failed to initialize";
    return solution;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(problem);
  solution.solved = status == Ipopt::Solve_Succeeded;
  solution.status = "IPOPT return status " + std::to_string(static_cast<int>(status));
  if (Ipopt::IsValid(app->Statistics())) solution.iterations = app->Statistics()->IterationCount();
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
