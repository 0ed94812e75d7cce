// Checks of the IPOPT side alone, independent of hitch's solvers: the solution is feasible,
// its cost is the single-shooting cost of its inputs, and it is stationary (finite-difference
// reduced gradient zero on free inputs, pointing out of the box on active bounds).
#include <gtest/gtest.h>

#include <cmath>

#include "components/ocp/rk4.hpp"
#include "tests/ipopt_reference/centralized_nlp.hpp"
#include "tests/ipopt_reference/paper_scenarios.hpp"

namespace hitch::ipopt_reference {
namespace {

class IpoptSolutionTest : public ::testing::TestWithParam<InitialOffset> {};

TEST_P(IpoptSolutionTest, IsFeasibleStationaryAndCostsWhatItsInputsCost) {
  const CentralizedNlp nlp = paper_problem(GetParam());
  const IpoptSolution solution = solve_with_ipopt(nlp);
  ASSERT_TRUE(solution.solved) << solution.status;

  const ocp::Rk4Integrator<Model> integrator(Model{}, nlp.interval_s, nlp.integrator_substeps);
  EXPECT_LT((solution.x[0] - nlp.initial_state).lpNorm<Eigen::Infinity>(), 1e-14);
  for (int k = 0; k < nlp.horizon; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    EXPECT_LT((solution.x[ks + 1] - integrator.step(solution.x[ks], solution.u[ks], nlp.parameters[ks]))
                  .lpNorm<Eigen::Infinity>(),
              1e-10)
        << "interval " << k;
    EXPECT_GE(solution.u[ks](0), nlp.input_lower(0) - 1e-12);
    EXPECT_LE(solution.u[ks](0), nlp.input_upper(0) + 1e-12);
    EXPECT_GE(solution.u[ks](1), nlp.input_lower(1) - 1e-12);
    EXPECT_LE(solution.u[ks](1), nlp.input_upper(1) + 1e-12);
  }
  EXPECT_NEAR(solution.cost, rollout_cost(nlp, solution.u), 1e-12 * std::max(1.0, solution.cost));

  constexpr double kStep = 1e-6;
  for (std::size_t k = 0; k < solution.u.size(); ++k) {
    for (int j = 0; j < 2; ++j) {
      std::vector<Input> plus = solution.u, minus = solution.u;
      plus[k](j) += kStep;
      minus[k](j) -= kStep;
      const double gradient = (rollout_cost(nlp, plus) - rollout_cost(nlp, minus)) / (2.0 * kStep);
      const double u = solution.u[k](j);
      if (u > nlp.input_upper(j) - 1e-8) {
        EXPECT_LT(gradient, 1e-6) << "u[" << k << "](" << j << ") at its upper bound";
      } else if (u < nlp.input_lower(j) + 1e-8) {
        EXPECT_GT(gradient, -1e-6) << "u[" << k << "](" << j << ") at its lower bound";
      } else {
        EXPECT_NEAR(gradient, 0.0, 1e-6) << "u[" << k << "](" << j << ")";
      }
    }
  }
}

// On the path the optimum is symmetric: straight ahead (the cost is not zero, the slip mu 0.9
// makes the bodies lag the 1 m/s references).
TEST(IpoptSolutionTest, OnThePathTheOptimumIsToDriveStraight) {
  const CentralizedNlp nlp = paper_problem(paper_offsets()[0]);
  const IpoptSolution solution = solve_with_ipopt(nlp);
  ASSERT_TRUE(solution.solved) << solution.status;
  for (const Input& u : solution.u) EXPECT_LT(u.lpNorm<Eigen::Infinity>(), 1e-7);
}

TEST(IpoptSolutionTest, TheLargeOffsetDrivesTheTractorSteeringToItsBound) {
  const CentralizedNlp nlp = paper_problem(paper_offsets().back());
  const IpoptSolution solution = solve_with_ipopt(nlp);
  ASSERT_TRUE(solution.solved) << solution.status;
  int at_bound = 0;
  for (const Input& u : solution.u) {
    if (std::abs(u(0)) > nlp.input_upper(0) - 1e-8 || std::abs(u(1)) > nlp.input_upper(1) - 1e-8) ++at_bound;
  }
  EXPECT_GT(at_bound, 0);
}

INSTANTIATE_TEST_SUITE_P(PaperOffsets, IpoptSolutionTest, ::testing::ValuesIn(paper_offsets()),
                         [](const ::testing::TestParamInfo<InitialOffset>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace hitch::ipopt_reference
