// The estimator's window problem solved two ways: the estimator's own Gauss-Newton iterations
// (its real-time iteration run to convergence: OcpSolver::solve_sqp_free on the window data the
// running estimator built) and IPOPT (exact first derivatives, the RK4 map in its stage form,
// its own interior point and Newton steps, from another starting point). Windows from
// simulated drives: a steady arc, a straight line (kappa and eta unexcited) and a slalom on
// low-slip ground. The converged trajectories agree within 1e-8 (states: m, rad and slip
// logits; slips; inputs: rad) and the costs within 1e-10 relative (measured: 1e-13 and 3e-14).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "components/nmhe/moving_horizon_estimator.hpp"
#include "components/nmhe/test/tractor_trailer_sim.hpp"
#include "components/ocp/small_cholesky.hpp"
#include "tests/ipopt_reference/nmhe_nlp.hpp"

namespace hitch::ipopt_reference::nmhe_window {
namespace {

using nmhe::MovingHorizonEstimator;
using nmhe::NmheSettings;
using nmhe::testing::TractorTrailerSim;
using nmhe::testing::TrueSlips;

struct Drive {
  std::string name;
  TrueSlips slips;
  double tractor_steering_rad;  // amplitude
  double trailer_steering_rad;
  double period_s;              // 0: constant steering
  double speed_mps;
};

std::vector<Drive> drives() {
  return {{"Arc", {0.9, 0.8, 0.85}, 0.2, 0.1, 0.0, 1.0},
          {"Straight", {0.9, 0.85, 0.9}, 0.0, 0.0, 0.0, 1.0},
          {"LowSlipSlalom", {0.6, 0.5, 0.7}, 0.3, -0.15, 4.0, 1.5}};
}

// The window of an estimator after `seconds` of the drive, as the NLP.
NmheNlp window_after(const Drive& drive, double seconds, MovingHorizonEstimator& nmhe) {
  TractorTrailerSim sim(drive.slips, 7);
  const double dt = nmhe.settings().interval_s;
  const int ticks = static_cast<int>(std::lround(seconds / dt));
  for (int i = 1; i <= ticks; ++i) {
    const double t = i * dt;
    const double phase = drive.period_s > 0.0 ? std::sin(2.0 * M_PI * t / drive.period_s) : 1.0;
    sim.advance(dt, drive.tractor_steering_rad * phase, drive.trailer_steering_rad * phase, drive.speed_mps);
    nmhe.update(sim.measure(), t);
  }
  const MovingHorizonEstimator::Solver& solver = nmhe.solver();
  NmheNlp nlp;
  nlp.model = nmhe::NmheModel({}, nmhe::SlipMap{nmhe.settings().slip_min, nmhe.settings().slip_max});
  nlp.horizon = solver.settings().horizon;
  nlp.interval_s = solver.settings().interval_s;
  nlp.integrator_substeps = solver.settings().integrator_substeps;
  nlp.parameters.assign(solver.parameters().begin(), solver.parameters().end());
  nlp.stage_reference.assign(solver.stage_references().begin(), solver.stage_references().end());
  nlp.terminal_reference = solver.terminal_reference();
  nlp.stage_weight = solver.settings().stage_weight;
  nlp.terminal_weight = solver.settings().terminal_weight;
  nlp.prior = solver.prior();
  nlp.prior_weight = solver.prior_weight();
  nlp.start_inputs.assign(solver.inputs().begin(), solver.inputs().end());
  return nlp;
}

class NmheAgreesWithIpoptTest : public ::testing::TestWithParam<Drive> {};

TEST_P(NmheAgreesWithIpoptTest, ConvergedWindowWithin1e8AndCostWithin1e10Relative) {
  std::string error;
  const auto owned = MovingHorizonEstimator::create(NmheSettings{}, hitch::model::VehicleGeometry{}, error);
  ASSERT_TRUE(owned) << error;
  MovingHorizonEstimator& nmhe = *owned;
  const NmheNlp nlp = window_after(GetParam(), 12.0, nmhe);
  ASSERT_EQ(nmhe.estimate().status, nmhe::NmheStatus::kOk);
  // The window is the estimator's problem: a positive definite arrival cost, every residual in.
  ASSERT_EQ(static_cast<int>(nlp.parameters.size()), nlp.horizon + 1);
  ASSERT_TRUE(ocp::SmallCholesky<nmhe::NmheModel::kStates>().compute(nlp.prior_weight));

  // The estimator's iterations run to convergence on its own window data, from the prior.
  MovingHorizonEstimator::Solver converged(nlp.model, nmhe.solver().settings());
  for (int k = 0; k <= nlp.horizon; ++k) converged.set_parameters(k, nlp.parameters[static_cast<std::size_t>(k)]);
  for (int k = 0; k < nlp.horizon; ++k) {
    converged.set_stage_reference(k, nlp.stage_reference[static_cast<std::size_t>(k)]);
  }
  converged.set_terminal_reference(nlp.terminal_reference);
  converged.set_full_prior(nlp.prior, nlp.prior_weight);
  ASSERT_EQ(converged.initialize(nlp.prior, nlp.start_inputs[0]), ocp::SolveStatus::kSuccess);
  ocp::SqpSettings sqp;
  sqp.max_iterations = 100;
  sqp.step_tolerance = 1e-11;
  const ocp::SqpResult<2> result = converged.solve_sqp_free(sqp);
  ASSERT_EQ(result.status, ocp::SolveStatus::kSuccess) << ocp::to_string(result.status);
  ASSERT_LE(result.step_norm, sqp.step_tolerance);

  const NmheIpoptSolution ipopt = solve_nmhe_with_ipopt(nlp);
  ASSERT_TRUE(ipopt.solved) << ipopt.status;

  double state_error = 0.0, input_error = 0.0, slip_error = 0.0, rti_error = 0.0;
  for (int k = 0; k <= nlp.horizon; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const auto& x = converged.states()[ks];
    state_error = std::max(state_error, (x - ipopt.x[ks]).cwiseAbs().maxCoeff());
    rti_error = std::max(rti_error, (nmhe.solver().states()[ks] - ipopt.x[ks]).cwiseAbs().maxCoeff());
    for (int j = nmhe::kLongitudinalSlip; j <= nmhe::kTrailerSideSlip; ++j) {
      slip_error = std::max(slip_error, std::abs(nlp.model.slip_map().slip(x(j)) -
                                                 nlp.model.slip_map().slip(ipopt.x[ks](j))));
    }
    if (k < nlp.horizon) input_error = std::max(input_error, (converged.inputs()[ks] - ipopt.u[ks]).cwiseAbs().maxCoeff());
  }
  const double cost_error = std::abs(result.objective - ipopt.cost) / std::max(std::abs(ipopt.cost), 1e-300);
  std::printf("[ margins  ] %s: |dx| %.2e, |du| %.2e rad, |dslip| %.2e, cost %.6g rel %.2e "
              "(%d Gauss-Newton iterations, IPOPT %d; the running estimator's one-iteration window %.2e off)\n",
              GetParam().name.c_str(), state_error, input_error, slip_error, ipopt.cost, cost_error, result.iterations,
              ipopt.iterations, rti_error);
  EXPECT_LT(state_error, 1e-8);
  EXPECT_LT(input_error, 1e-8);
  EXPECT_LT(slip_error, 1e-8);
  EXPECT_LT(cost_error, 1e-10);
  // The converged cost is what this trajectory costs (no shooting gap left).
  EXPECT_LT(converged.max_shooting_gap(), 1e-9);
  EXPECT_NEAR(converged.objective(), result.objective, 1e-12 * std::abs(result.objective));
}

INSTANTIATE_TEST_SUITE_P(SimulatedDrives, NmheAgreesWithIpoptTest, ::testing::ValuesIn(drives()),
                         [](const ::testing::TestParamInfo<Drive>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace hitch::ipopt_reference::nmhe_window
