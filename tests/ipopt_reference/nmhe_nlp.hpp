#pragma once
// The estimator's window problem (paper eq. (11) as components/nmhe poses it) as a plain NLP
// for IPOPT, the independent reference its Gauss-Newton iterations are checked against.
// Multiple shooting over the estimator's model, the same nonlinear least-squares cost:
//   0.5 (x_0 - x_prior)' W_prior (x_0 - x_prior)
//   + sum_{k<N} 0.5 |y(x_k, u_k, p_k) - yr_k|^2_W  +  0.5 |y_N(x_N, p_N) - yr_N|^2_WN
//   s.t. x_{k+1} = F(x_k, u_k, p_k),  x_0 and every u_k free, no bounds (the slips are logits).
// F is the RK4 map in its stage form (ocp::Rk4Integrator<NmheModel, false>: the chain rule
// through four stages), not the closed form the estimator uses, so the dynamics are computed
// by other code. Gradients and the constraint Jacobian are exact. The cost's Hessian is exact
// (the outputs are linear in x and u), the dynamics' curvature is by differences of the exact
// Jacobian (multiple_shooting_tnlp.hpp).

#include <Eigen/Core>

#include <vector>

#include "components/nmhe/nmhe_model.hpp"
#include "tests/ipopt_reference/shooting_solution.hpp"

namespace hitch::ipopt_reference {

struct NmheNlp {
  using State = nmhe::NmheModel::State;
  using Input = nmhe::NmheModel::Input;
  using Parameters = nmhe::NmheModel::Parameters;
  using StageOutput = Eigen::Matrix<double, nmhe::NmheProblem::kStageOutputs, 1>;
  using TerminalOutput = Eigen::Matrix<double, nmhe::NmheProblem::kTerminalOutputs, 1>;

  nmhe::NmheModel model;
  int horizon = 10;
  double interval_s = 0.05;
  int integrator_substeps = 1;
  std::vector<Parameters> parameters;        // k = 0..N
  std::vector<StageOutput> stage_reference;  // k = 0..N-1
  TerminalOutput terminal_reference = TerminalOutput::Zero();
  StageOutput stage_weight = StageOutput::Ones();         // diagonal of W
  TerminalOutput terminal_weight = TerminalOutput::Ones();  // diagonal of WN
  State prior = State::Zero();
  Eigen::Matrix<double, nmhe::NmheModel::kStates, nmhe::NmheModel::kStates> prior_weight =
      Eigen::Matrix<double, nmhe::NmheModel::kStates, nmhe::NmheModel::kStates>::Zero();
  std::vector<Input> start_inputs;  // IPOPT starts from the prior rolled out with these
};

using NmheIpoptSolution = ShootingSolution<NmheNlp::State, NmheNlp::Input>;

NmheIpoptSolution solve_nmhe_with_ipopt(const NmheNlp& nlp, double tolerance = 1e-11);

}  // namespace hitch::ipopt_reference
