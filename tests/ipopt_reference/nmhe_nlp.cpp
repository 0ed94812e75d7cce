#include "tests/ipopt_reference/nmhe_nlp.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <cassert>

#include "components/ocp/rk4.hpp"

namespace hitch::ipopt_reference {
namespace nmhe_window {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using nmhe::NmheModel;
using nmhe::NmheProblem;
using State = NmheNlp::State;
using Input = NmheNlp::Input;
using StageIntegrator = ocp::Rk4Integrator<NmheModel, false>;

constexpr int kNx = NmheModel::kStates;
constexpr int kNu = NmheModel::kInputs;
constexpr int kNz = kNx + kNu;  // one interval's variables (x_k, u_k)
constexpr int kNy = NmheProblem::kStageOutputs;
constexpr int kNyN = NmheProblem::kTerminalOutputs;
constexpr int kStageHessianEntries = kNz * (kNz + 1) / 2;
constexpr int kTerminalHessianEntries = kNx * (kNx + 1) / 2;
constexpr double kHessianStep = 1e-5;
using Stage11 = Eigen::Matrix<double, kNz, 1>;
using StageJacobian = Eigen::Matrix<double, kNx, kNz>;

struct StageResidual {
  Eigen::Matrix<double, kNy, 1> r;  // W^(1/2) (y - yr)
  Eigen::Matrix<double, kNy, kNz> jacobian;
};

// Variables: z_k = (x_k, u_k) for k = 0..N-1 at offset 11k, then x_N at 11N.
class NmheTnlp : public Ipopt::TNLP {
 public:
  NmheTnlp(const NmheNlp& nlp, NmheIpoptSolution& out)
      : nlp_(nlp), integrator_(nlp.model, nlp.interval_s, nlp.integrator_substeps), out_(out) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    const int N = nlp_.horizon;
    n = kNz * N + kNx;
    m = kNx * N;
    nnz_jac_g = N * (kNx * kNz + kNx);
    nnz_h_lag = N * kStageHessianEntries + kTerminalHessianEntries;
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
    State x = nlp_.prior;
    for (int k = 0; k < nlp_.horizon; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      Eigen::Map<State>(w + kNz * k) = x;
      Eigen::Map<Input>(w + kNz * k + kNx) = nlp_.start_inputs[ks];
      x = integrator_.step(x, nlp_.start_inputs[ks], nlp_.parameters[ks]);
    }
    Eigen::Map<State>(w + kNz * nlp_.horizon) = x;
    return true;
  }

  bool eval_f(Index, const Number* w, bool, Number& obj_value) override {
    const State d = state(w, 0) - nlp_.prior;
    double cost = 0.5 * d.dot(nlp_.prior_weight * d);
    for (int k = 0; k < nlp_.horizon; ++k) cost += 0.5 * stage_residual(w, k).r.squaredNorm();
    Eigen::Matrix<double, kNyN, 1> r;
    Eigen::Matrix<double, kNyN, kNx> r_x;
    terminal_residual(w, r, r_x);
    obj_value = cost + 0.5 * r.squaredNorm();
    return true;
  }

  bool eval_grad_f(Index n, const Number* w, bool, Number* grad_f) override {
    for (Index i = 0; i < n; ++i) grad_f[i] = 0.0;
    Eigen::Map<State> prior_gradient(grad_f);
    prior_gradient = nlp_.prior_weight * (state(w, 0) - nlp_.prior);
    for (int k = 0; k < nlp_.horizon; ++k) {
      const StageResidual s = stage_residual(w, k);
      Eigen::Map<Eigen::Matrix<double, kNz, 1>>(grad_f + kNz * k) += s.jacobian.transpose() * s.r;
    }
    Eigen::Matrix<double, kNyN, 1> r;
    Eigen::Matrix<double, kNyN, kNx> r_x;
    terminal_residual(w, r, r_x);
    Eigen::Map<State>(grad_f + kNz * nlp_.horizon) += r_x.transpose() * r;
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
        const StageJacobian jac = stage_jacobian(w, k, Stage11::Zero());
        for (int r = 0; r < kNx; ++r) {
          for (int c = 0; c < kNz; ++c) values[e++] = -jac(r, c);
          values[e++] = 1.0;
        }
      }
    }
    return true;
  }

  // Lower triangles: per interval the block of (x_k, u_k), then x_N's. The cost's Hessian is
  // exact and constant (outputs linear in x and u; the prior on x_0); the dynamics' curvature
  // -lambda' d2F/dz2 is by central differences of the exact Jacobian (error O(h^2), h = 1e-5):
  // it only steers IPOPT's Newton steps, the KKT point is that of the exact first derivatives.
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
      Eigen::Matrix<double, kNz, kNz> hessian;
      for (int j = 0; j < kNz; ++j) {
        const Stage11 step = Stage11::Unit(j) * kHessianStep;
        const Stage11 plus = -(stage_jacobian(w, k, step).transpose() * multiplier);
        const Stage11 minus = -(stage_jacobian(w, k, -step).transpose() * multiplier);
        hessian.col(j) = (plus - minus) / (2.0 * kHessianStep);
      }
      hessian = (0.5 * (hessian + hessian.transpose())).eval();
      const StageResidual s = stage_residual(w, k);
      hessian += obj_factor * s.jacobian.transpose() * s.jacobian;
      if (k == 0) hessian.topLeftCorner<kNx, kNx>() += obj_factor * nlp_.prior_weight;
      for (int r = 0; r < kNz; ++r) {
        for (int c = 0; c <= r; ++c) values[e++] = hessian(r, c);
      }
    }
    Eigen::Matrix<double, kNyN, 1> r_n;
    Eigen::Matrix<double, kNyN, kNx> r_x;
    if (values != nullptr) terminal_residual(w, r_n, r_x);
    const Eigen::Matrix<double, kNx, kNx> terminal = r_x.transpose() * r_x;
    for (int r = 0; r < kNx; ++r) {
      for (int c = 0; c <= r; ++c) {
        if (values == nullptr) {
          i_row[e] = kNz * nlp_.horizon + r;
          j_col[e] = kNz * nlp_.horizon + c;
        } else {
          values[e] = obj_factor * terminal(r, c);
        }
        ++e;
      }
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
  StageJacobian stage_jacobian(const Number* w, int k, const Stage11& offset) const {
    State next;
    StageIntegrator::StateJacobian a;
    StageIntegrator::InputJacobian b;
    integrator_.step_with_sensitivities(state(w, k) + offset.head<kNx>(), input(w, k) + offset.tail<kNu>(),
                                        nlp_.parameters[static_cast<std::size_t>(k)], next, a, b);
    StageJacobian jac;
    jac << a, b;
    return jac;
  }

  StageResidual stage_residual(const Number* w, int k) const {
    const auto ks = static_cast<std::size_t>(k);
    Eigen::Matrix<double, kNy, 1> y;
    Eigen::Matrix<double, kNy, kNx> y_x;
    Eigen::Matrix<double, kNy, kNu> y_u;
    NmheProblem::stage_output(state(w, k), input(w, k), nlp_.parameters[ks], y, y_x, y_u);
    const Eigen::Matrix<double, kNy, 1> root = nlp_.stage_weight.cwiseSqrt();
    StageResidual s;
    s.r = root.cwiseProduct(y - nlp_.stage_reference[ks]);
    s.jacobian << root.asDiagonal() * y_x, root.asDiagonal() * y_u;
    return s;
  }

  void terminal_residual(const Number* w, Eigen::Matrix<double, kNyN, 1>& r,
                         Eigen::Matrix<double, kNyN, kNx>& r_x) const {
    Eigen::Matrix<double, kNyN, 1> y;
    Eigen::Matrix<double, kNyN, kNx> y_x;
    NmheProblem::terminal_output(state(w, nlp_.horizon), nlp_.parameters[static_cast<std::size_t>(nlp_.horizon)], y,
                                 y_x);
    const Eigen::Matrix<double, kNyN, 1> root = nlp_.terminal_weight.cwiseSqrt();
    r = root.cwiseProduct(y - nlp_.terminal_reference);
    r_x = root.asDiagonal() * y_x;
  }

  const NmheNlp& nlp_;
  StageIntegrator integrator_;
  NmheIpoptSolution& out_;
};

}  // namespace
}  // namespace nmhe_window

NmheIpoptSolution solve_nmhe_with_ipopt(const NmheNlp& nlp, double tolerance) {
  NmheIpoptSolution solution;
  Ipopt::SmartPtr<Ipopt::TNLP> problem = new nmhe_window::NmheTnlp(nlp, solution);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", tolerance);
  app->Options()->SetNumericValue("dual_inf_tol", tolerance);
  app->Options()->SetIntegerValue("max_iter", 500);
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

}  // namespace hitch::ipopt_reference
