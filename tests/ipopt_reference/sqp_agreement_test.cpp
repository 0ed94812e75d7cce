// hitch's full SQP (generalized Gauss-Newton over RiccatiIpm QPs) and IPOPT
// (exact first derivatives, its own interior point) solve the centralized paper problem from
// several initial states; the first inputs agree within 1e-6 rad and the optimal costs within
// 1e-8 relative. The NLP handed to IPOPT takes its weights, bounds, horizon and integrator
// straight from the CentralizedNmpc's own OCP settings, so both solve the same problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "components/nmpc/nmpc_controller.hpp"
#include "tests/ipopt_reference/centralized_nlp.hpp"
#include "tests/ipopt_reference/paper_scenarios.hpp"

namespace hitch::ipopt_reference {
namespace {

// Nodes of the controller from the NLP's per-node data (the inverse of what the IPOPT NLP reads).
void load_controller(const CentralizedNlp& nlp, nmpc::CentralizedNmpc& controller) {
  for (int k = 0; k <= nlp.horizon; ++k) {
    const State& r = nlp.state_reference[static_cast<std::size_t>(k)];
    const Parameters& p = nlp.parameters[static_cast<std::size_t>(std::min(k, nlp.horizon - 1))];
    controller.set_node(k, nmpc::NodeReference{r(0), r(1), r(2), r(3), r(4), r(5)},
                        nmpc::NodeSignals{p(0), p(1), p(2), p(3), p(4)});
  }
  controller.set_measured_steering({nlp.input_reference[0](0), nlp.input_reference[0](1)});
}

class SqpAgreesWithIpoptTest : public ::testing::TestWithParam<InitialOffset> {};

TEST_P(SqpAgreesWithIpoptTest, FirstInputsWithinMicroradianAndCostsWithin1e8Relative) {
  std::string created_error;
  auto created = nmpc::CentralizedNmpc::create(nmpc::NmpcConfig{}, created_error);
  ASSERT_TRUE(created) << created_error;
  nmpc::CentralizedNmpc& controller = *created;

  CentralizedNlp nlp = paper_problem(GetParam());
  const auto& settings = controller.solver().settings();
  nlp.horizon = settings.horizon;
  nlp.interval_s = settings.interval_s;
  nlp.integrator_substeps = settings.integrator_substeps;
  nlp.state_weight = settings.stage_weight.head<6>();
  nlp.input_weight = settings.stage_weight.tail<2>();
  nlp.terminal_weight = settings.terminal_weight;
  nlp.input_lower = settings.input_lower;
  nlp.input_upper = settings.input_upper;

  load_controller(nlp, controller);
  ASSERT_EQ(controller.reset(nlp.initial_state), ocp::SolveStatus::kSuccess);
  ocp::SqpSettings sqp;
  sqp.max_iterations = 100;
  sqp.step_tolerance = 1e-11;
  const ocp::SqpResult<2> hitch_result = controller.solve_sqp(nlp.initial_state, sqp);
  ASSERT_EQ(hitch_result.status, ocp::SolveStatus::kSuccess) << ocp::to_string(hitch_result.status);

  const IpoptSolution ipopt = solve_with_ipopt(nlp);
  ASSERT_TRUE(ipopt.solved) << ipopt.status;

  // The margins, for the log: how far inside the tolerances the two solvers are.
  std::printf("[ margins  ] %s: |du0| %.2e rad, cost rel %.2e (hitch %d SQP iterations, IPOPT %d)\n",
              GetParam().name.c_str(), (hitch_result.input - ipopt.u[0]).cwiseAbs().maxCoeff(),
              std::abs(hitch_result.objective - ipopt.cost) / std::max(std::abs(ipopt.cost), 1e-300),
              hitch_result.iterations, ipopt.iterations);
  EXPECT_NEAR(hitch_result.input(0), ipopt.u[0](0), 1e-6);
  EXPECT_NEAR(hitch_result.input(1), ipopt.u[0](1), 1e-6);
  EXPECT_NEAR(hitch_result.objective, ipopt.cost, 1e-8 * std::abs(ipopt.cost) + 1e-14)
      << "hitch " << hitch_result.iterations << " SQP iterations, IPOPT " << ipopt.iterations;
  // Both costs are of the same function: IPOPT's own inputs rolled out cost what IPOPT reports.
  EXPECT_NEAR(rollout_cost(nlp, ipopt.u), ipopt.cost, 1e-12 * std::abs(ipopt.cost) + 1e-14);
}

INSTANTIATE_TEST_SUITE_P(PaperOffsets, SqpAgreesWithIpoptTest, ::testing::ValuesIn(paper_offsets()),
                         [](const ::testing::TestParamInfo<InitialOffset>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace hitch::ipopt_reference
