#pragma once
// The centralized NMPC problem as a plain NLP for IPOPT, the independent reference solver that
// hitch's own SQP is checked against. Multiple shooting over the same RK4 map hitch uses
// (components/ocp/rk4.hpp), the same linear least-squares cost in hitch's convention:
//   sum_{k<N} 0.5 |x_k - xr_k|^2_Wx + 0.5 |u_k - ur_k|^2_Wu  +  0.5 |x_N - xr_N|^2_WxN
//   s.t. x_0 = x0, x_{k+1} = F(x_k, u_k, p_k), lbu <= u_k <= ubu.
// Gradients and the constraint Jacobian are exact (RK4 forward sensitivities); the Hessian of
// the Lagrangian is the exact constant cost Hessian plus the dynamics' curvature
// -sum lambda_k' d2F/dz2, taken by central differences of the EXACT Jacobian (error O(h^2) with
// h = 1e-5, about 1e-10): it only steers IPOPT's Newton steps, while the KKT point IPOPT
// converges to is defined by the exact first derivatives.
#include <Eigen/Core>

#include <vector>

#include "components/model/tractor_trailer_model.hpp"
#include "tests/ipopt_reference/shooting_solution.hpp"

namespace hitch::ipopt_reference {

using Model = model::TractorTrailerModel;
using State = Model::State;
using Input = Model::Input;
using Parameters = Model::Parameters;

struct CentralizedNlp {
  int horizon = 15;
  double interval_s = 0.2;
  int integrator_substeps = 1;
  State initial_state = State::Zero();
  std::vector<Parameters> parameters;     // per interval k = 0..N-1
  std::vector<State> state_reference;     // per node k = 0..N
  std::vector<Input> input_reference;     // per interval k = 0..N-1
  State state_weight = State::Zero();     // diagonal of Wx
  Input input_weight = Input::Zero();     // diagonal of Wu
  State terminal_weight = State::Zero();  // diagonal of WxN
  Input input_lower = Input::Constant(-1e20);
  Input input_upper = Input::Constant(1e20);
};

using IpoptSolution = ShootingSolution<State, Input>;

// Solves with IPOPT to `tolerance` (its `tol`, also the bound on the constraint violation).
IpoptSolution solve_with_ipopt(const CentralizedNlp& nlp, double tolerance = 1e-12);

// The objective of an input sequence from nlp.initial_state by single shooting (same RK4),
// for checks independent of IPOPT.
double rollout_cost(const CentralizedNlp& nlp, const std::vector<Input>& u);

}  // namespace hitch::ipopt_reference
