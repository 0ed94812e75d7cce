// The Riccati and sparse LDL backends run the same interior point method: same iterates up to
// rounding, so the same solution to well below the solver tolerance.
#include <gtest/gtest.h>

#include "components/ocp/riccati_ipm.hpp"
#include "components/ocp/sparse_ldl_ipm.hpp"
#include "components/ocp/test/qp_test_problems.hpp"

namespace hitch::ocp {
namespace {

template <int NX, int NU>
void expect_backends_agree(int horizon, unsigned seed, bool state_bounds, bool fixed_x0) {
  auto qp = test::random_qp<NX, NU>(horizon, seed, state_bounds);
  qp.initial_state_fixed = fixed_x0;
  if (!fixed_x0) qp.stages[0].Q.diagonal().array() += 1.0;  // a prior on the free x_0
  // 1e-9, not tighter: without FMA (the sanitizer build) the Riccati backend's Schur
  // complements lose PD-ness to rounding on two of these QPs below about 1e-10.
  SolveBudget budget;
  budget.tolerance = 1e-9;
  RiccatiIpmSolver<NX, NU> riccati(horizon);
  SparseLdlIpmSolver<NX, NU> ldl(horizon);
  QpSolution<NX, NU> a(horizon);
  QpSolution<NX, NU> b(horizon);
  ASSERT_EQ(riccati.solve(qp, a, budget), SolveStatus::kSuccess)
      << "N=" << horizon << " seed=" << seed << " state bounds=" << state_bounds;
  ASSERT_EQ(ldl.solve(qp, b, budget), SolveStatus::kSuccess)
      << "N=" << horizon << " seed=" << seed << " state bounds=" << state_bounds;
  EXPECT_LT(test::max_primal_difference(a, b), 1e-8)
      << "N=" << horizon << " seed=" << seed << " state bounds=" << state_bounds;
  // The multipliers of a soft bound whose slack ends at its kink (violation exactly zero) are
  // not unique, so on random QPs the duals are held to a looser, relative 1e-6.
  EXPECT_LT(test::max_dual_difference(a, b), 1e-6)
      << "N=" << horizon << " seed=" << seed << " state bounds=" << state_bounds;
  EXPECT_NEAR(a.objective, b.objective, 1e-9 * (1.0 + std::abs(a.objective)));
}

TEST(QpBackendAgreementTest, RiccatiAndSparseLdlAgreeOnRandomQps) {
  for (unsigned seed = 20; seed < 26; ++seed) {
    for (const bool state_bounds : {false, true}) {
      for (const bool fixed_x0 : {true, false}) {
        expect_backends_agree<6, 2>(15, seed, state_bounds, fixed_x0);
        expect_backends_agree<6, 1>(10, seed, state_bounds, fixed_x0);
        expect_backends_agree<3, 1>(8, seed, state_bounds, fixed_x0);
        expect_backends_agree<9, 2>(12, seed, state_bounds, fixed_x0);
      }
    }
  }
}

TEST(QpBackendAgreementTest, WarmResolveAgreesAcrossBackends) {
  const auto qp = test::random_qp<6, 2>(15, 30, true);
  SolveBudget budget;
  budget.tolerance = 1e-10;
  RiccatiIpmSolver<6, 2> riccati(15);
  SparseLdlIpmSolver<6, 2> ldl(15);
  QpSolution<6, 2> a(15);
  QpSolution<6, 2> b(15);
  ASSERT_EQ(riccati.solve(qp, a, budget), SolveStatus::kSuccess);
  ASSERT_EQ(ldl.solve(qp, b, budget), SolveStatus::kSuccess);
  ASSERT_TRUE(riccati.prepare_resolve());
  ASSERT_TRUE(ldl.prepare_resolve());
  const Eigen::Matrix<double, 6, 1> measured = qp.initial_state * 1.05;
  ASSERT_EQ(riccati.resolve_with_initial_state(measured, a, budget), SolveStatus::kSuccess);
  ASSERT_EQ(ldl.resolve_with_initial_state(measured, b, budget), SolveStatus::kSuccess);
  EXPECT_LT(test::max_primal_difference(a, b), 1e-8);
  EXPECT_LT(test::max_dual_difference(a, b), 1e-8);
}

}  // namespace
}  // namespace hitch::ocp
