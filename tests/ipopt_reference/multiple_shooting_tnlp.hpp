#pragma once
// What both IPOPT references share: a multiple-shooting NLP over an RK4 map F. The variables
// are z_k = (x_k, u_k) for k = 0..N-1 at offset (nx + nu) k, then x_N; the constraints
// x_{k+1} - F(x_k, u_k, p_k) = 0 with their exact Jacobian (RK4 forward sensitivities). The
// Hessian of the Lagrangian's dynamics part, -lambda_k' d2F/dz2, is taken by central differences
// of that exact Jacobian (error O(h^2) with h = 1e-5): it only steers IPOPT's Newton steps, while
// the KKT point IPOPT converges to is defined by the exact first derivatives. A problem adds its
// cost, its bounds and its starting point.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "tests/ipopt_reference/shooting_solution.hpp"

namespace hitch::ipopt_reference {

template <class Integrator>
class MultipleShootingTnlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;
  using State = typename Integrator::State;
  using Input = typename Integrator::Input;
  using Parameters = typename Integrator::Parameters;
  using Solution = ShootingSolution<State, Input>;
  static constexpr int kNx = static_cast<int>(State::RowsAtCompileTime);
  static constexpr int kNu = static_cast<int>(Input::RowsAtCompileTime);
  static constexpr int kNz = kNx + kNu;  // one interval's variables (x_k, u_k)
  using StageVector = Eigen::Matrix<double, kNz, 1>;
  using StageJacobian = Eigen::Matrix<double, kNx, kNz>;
  using StageBlock = Eigen::Matrix<double, kNz, kNz>;

  // Row-major per interval: the dense -[A B] block, then +I on x_{k+1}.
  bool eval_g(Index, const Number* w, bool, Index, Number* g) override {
    for (int k = 0; k < horizon_; ++k) {
      Eigen::Map<State>(g + kNx * k) = state(w, k + 1) - integrator_.step(state(w, k), input(w, k), parameters(k));
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* w, bool, Index, Index, Index* i_row, Index* j_col, Number* values) override {
    Index e = 0;
    for (int k = 0; k < horizon_; ++k) {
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
        const StageJacobian jac = stage_jacobian(w, k, StageVector::Zero());
        for (int r = 0; r < kNx; ++r) {
          for (int c = 0; c < kNz; ++c) values[e++] = -jac(r, c);
          values[e++] = 1.0;
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* w, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.cost = obj_value;
    out_.x.clear();
    out_.u.clear();
    for (int k = 0; k < horizon_; ++k) {
      out_.x.push_back(state(w, k));
      out_.u.push_back(input(w, k));
    }
    out_.x.push_back(state(w, horizon_));
  }

 protected:
  MultipleShootingTnlp(const Integrator& integrator, int horizon, const std::vector<Parameters>& parameters,
                       Solution& out)
      : integrator_(integrator), horizon_(horizon), parameters_(parameters), out_(out) {}

  // The sizes of z and of the dynamics' constraints and Jacobian; the problem adds its Hessian's.
  void shooting_sizes(Index& n, Index& m, Index& nnz_jac_g) const {
    n = kNz * horizon_ + kNx;
    m = kNx * horizon_;
    nnz_jac_g = horizon_ * (kNx * kNz + kNx);
  }

  // x_0 rolled out with `inputs` (one per interval) into w: a feasible start.
  void write_rollout(State x, const std::vector<Input>& inputs, Number* w) const {
    for (int k = 0; k < horizon_; ++k) {
      const Input& u = inputs[static_cast<std::size_t>(k)];
      Eigen::Map<State>(w + kNz * k) = x;
      Eigen::Map<Input>(w + kNz * k + kNx) = u;
      x = integrator_.step(x, u, parameters(k));
    }
    Eigen::Map<State>(w + kNz * horizon_) = x;
  }

  // The interval's block of -lambda_k' d2F/dz2 (symmetrized).
  StageBlock dynamics_curvature(const Number* w, const Number* lambda, int k) const {
    constexpr double kStep = 1e-5;
    const Eigen::Map<const State> multiplier(lambda + kNx * k);
    StageBlock curvature;
    for (int j = 0; j < kNz; ++j) {
      const StageVector step = StageVector::Unit(j) * kStep;
      const StageVector plus = -(stage_jacobian(w, k, step).transpose() * multiplier);
      const StageVector minus = -(stage_jacobian(w, k, -step).transpose() * multiplier);
      curvature.col(j) = (plus - minus) / (2.0 * kStep);
    }
    return 0.5 * (curvature + curvature.transpose());
  }

  // The lower triangle of interval k's block, at `e` onwards (its pattern when values is null).
  static void write_stage_block(int k, const StageBlock& block, Index& e, Index* i_row, Index* j_col,
                                Number* values) {
    for (int r = 0; r < kNz; ++r) {
      for (int c = 0; c <= r; ++c) {
        if (values == nullptr) {
          i_row[e] = kNz * k + r;
          j_col[e] = kNz * k + c;
        } else {
          values[e] = block(r, c);
        }
        ++e;
      }
    }
  }

  static State state(const Number* w, int k) { return Eigen::Map<const State>(w + kNz * k); }
  static Input input(const Number* w, int k) { return Eigen::Map<const Input>(w + kNz * k + kNx); }
  const Parameters& parameters(int k) const { return parameters_[static_cast<std::size_t>(k)]; }
  int horizon() const { return horizon_; }
  const Integrator& integrator() const { return integrator_; }

 private:
  // d F / d (x_k, u_k) at z_k + offset.
  StageJacobian stage_jacobian(const Number* w, int k, const StageVector& offset) const {
    State next;
    typename Integrator::StateJacobian a;
    typename Integrator::InputJacobian b;
    integrator_.step_with_sensitivities(state(w, k) + offset.template head<kNx>(),
                                        input(w, k) + offset.template tail<kNu>(), parameters(k), next, a, b);
    StageJacobian jac;
    jac << a, b;
    return jac;
  }

  Integrator integrator_;
  int horizon_;
  const std::vector<Parameters>& parameters_;
  Solution& out_;
};

// Solves `problem` to `tolerance` (IPOPT's tol, and the bound on the constraint violation and the
// dual infeasibility); `configure` sets the problem's own options.
template <class Solution, class Configure>
void solve_with_ipopt_into(Ipopt::SmartPtr<Ipopt::TNLP> problem, double tolerance, Solution& solution,
                           Configure configure) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", tolerance);
  app->Options()->SetNumericValue("dual_inf_tol", tolerance);
  app->Options()->SetIntegerValue("max_iter", 500);
  configure(*app->Options());
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    solution.status = "IPOPT failed to initialize";
    return;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(problem);
  solution.solved = status == Ipopt::Solve_Succeeded;
  solution.status = "IPOPT return status " + std::to_string(static_cast<int>(status));
  if (Ipopt::IsValid(app->Statistics())) solution.iterations = app->Statistics()->IterationCount();
}

}  // namespace hitch::ipopt_reference
