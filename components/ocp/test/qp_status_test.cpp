// Every solve returns an explicit status; rejected input leaves the solution untouched.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "components/ocp/riccati_ipm.hpp"
#include "components/ocp/sparse_ldl_ipm.hpp"
#include "components/ocp/test/qp_test_problems.hpp"

namespace hitch::ocp {
namespace {

using test::random_qp;

// Advances by a fixed amount on every reading, so a deadline expires after a known number
// of clock reads (one per iteration after the first).
class SteppingClock final : public SolverClock {
 public:
  explicit SteppingClock(std::int64_t step_ns) : step_ns_(step_ns) {}
  std::int64_t now_ns() const noexcept override {
    now_ += step_ns_;
    ++reads_;
    return now_;
  }
  int reads() const { return reads_; }

 private:
  std::int64_t step_ns_;
  mutable std::int64_t now_ = 0;
  mutable int reads_ = 0;
};

QpSolution<6, 2> marked_solution(int horizon) {
  QpSolution<6, 2> sol(horizon);
  for (auto& x : sol.x) x.setConstant(42.0);
  sol.objective = 42.0;
  sol.iterations = 42;
  sol.status = SolveStatus::kMaxIterations;
  return sol;
}

void expect_untouched(const QpSolution<6, 2>& sol) {
  for (const auto& x : sol.x) EXPECT_EQ(x, (Eigen::Matrix<double, 6, 1>::Constant(42.0)));
  EXPECT_EQ(sol.objective, 42.0);
  EXPECT_EQ(sol.iterations, 42);
  EXPECT_EQ(sol.status, SolveStatus::kMaxIterations);
}

template <typename Solver>
class QpStatusTest : public ::testing::Test {};
using StatusBackends = ::testing::Types<RiccatiIpmSolver<6, 2>, SparseLdlIpmSolver<6, 2>>;
TYPED_TEST_SUITE(QpStatusTest, StatusBackends);

TYPED_TEST(QpStatusTest, NanInDynamicsIsRejectedAndSolutionUntouched) {
  auto qp = random_qp<6, 2>(6, 1, true);
  qp.stages[3].A(2, 4) = std::numeric_limits<double>::quiet_NaN();
  TypeParam solver(6);
  auto sol = marked_solution(6);
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kNonFiniteInput);
  expect_untouched(sol);
}

TYPED_TEST(QpStatusTest, InfiniteCostGradientOrNanBoundIsRejected) {
  TypeParam solver(6);
  auto qp = random_qp<6, 2>(6, 2, true);
  qp.stages[6].q[1] = std::numeric_limits<double>::infinity();
  auto sol = marked_solution(6);
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kNonFiniteInput);
  qp = random_qp<6, 2>(6, 2, true);
  qp.stages[1].ubu[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kNonFiniteInput);
  qp = random_qp<6, 2>(6, 2, true);
  qp.initial_state[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kNonFiniteInput);
  expect_untouched(sol);
}

TYPED_TEST(QpStatusTest, InfiniteBoundsAreAbsentNotInvalid) {
  auto qp = random_qp<6, 2>(6, 3, false);
  qp.stages[2].lbu.setConstant(-std::numeric_limits<double>::infinity());
  qp.stages[4].ubx.setConstant(std::numeric_limits<double>::infinity());
  TypeParam solver(6);
  QpSolution<6, 2> sol(6);
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kSuccess);
  EXPECT_EQ(sol.lam_lbu[2], Eigen::Vector2d::Zero());
}

TYPED_TEST(QpStatusTest, LowerInputBoundAboveUpperIsInfeasible) {
  auto qp = random_qp<6, 2>(6, 4, false);
  qp.stages[5].lbu[1] = 0.3;
  qp.stages[5].ubu[1] = 0.2;
  TypeParam solver(6);
  auto sol = marked_solution(6);
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kInfeasible);
  expect_untouched(sol);
}

TYPED_TEST(QpStatusTest, ProblemOfAnotherHorizonIsRejected) {
  const auto qp = random_qp<6, 2>(7, 5, false);
  TypeParam solver(6);
  auto sol = marked_solution(6);
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kNonFiniteInput);
  expect_untouched(sol);
}

TYPED_TEST(QpStatusTest, IterationLimitReturnsMaxIterationsWithLastIterate) {
  const auto qp = random_qp<6, 2>(10, 6, true);
  TypeParam solver(10);
  QpSolution<6, 2> sol(10);
  SolveBudget budget;
  budget.max_iterations = 2;
  EXPECT_EQ(solver.solve(qp, sol, budget), SolveStatus::kMaxIterations);
  EXPECT_EQ(sol.iterations, 2);
  EXPECT_EQ(sol.status, SolveStatus::kMaxIterations);
  EXPECT_GT(sol.kkt_residual, budget.tolerance);
  for (const auto& x : sol.x) EXPECT_TRUE(x.allFinite());
}

TYPED_TEST(QpStatusTest, DeadlineIsCheckedBetweenIterations) {
  const auto qp = random_qp<6, 2>(10, 7, true);
  TypeParam solver(10);
  QpSolution<6, 2> sol(10);
  SteppingClock clock(1000);
  SolveBudget budget;
  budget.clock = &clock;
  budget.deadline_ns = 2500;  // reads return 1000, 2000, 3000: expires at the third read
  EXPECT_EQ(solver.solve(qp, sol, budget), SolveStatus::kTimeout);
  EXPECT_EQ(clock.reads(), 3);
  EXPECT_EQ(sol.iterations, 3);
  EXPECT_EQ(sol.status, SolveStatus::kTimeout);
  for (const auto& u : sol.u) EXPECT_TRUE(u.allFinite());
}

TYPED_TEST(QpStatusTest, OverflowingIterationGivesNonFiniteResultAndFiniteIterate) {
  auto qp = random_qp<6, 2>(4, 8, false);
  // Finite data whose first dynamics residual A x_0 + b_0 overflows.
  qp.stages[0].A.setIdentity();
  qp.stages[0].b.setConstant(1e308);
  qp.initial_state.setConstant(1e308);
  TypeParam solver(4);
  QpSolution<6, 2> sol(4);
  EXPECT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kNonFiniteResult);
  EXPECT_EQ(sol.status, SolveStatus::kNonFiniteResult);
  for (const auto& x : sol.x) EXPECT_TRUE(x.allFinite());
  for (const auto& u : sol.u) EXPECT_TRUE(u.allFinite());
}

TYPED_TEST(QpStatusTest, ResolveWithoutPreviousSolveIsRejected) {
  TypeParam solver(6);
  auto sol = marked_solution(6);
  EXPECT_FALSE(solver.prepare_resolve());
  EXPECT_EQ(solver.resolve_with_initial_state(Eigen::Matrix<double, 6, 1>::Zero(), sol, SolveBudget{}),
            SolveStatus::kNonFiniteInput);
  expect_untouched(sol);
}

TYPED_TEST(QpStatusTest, ResolveWithNonFiniteStateIsRejected) {
  const auto qp = random_qp<6, 2>(6, 9, false);
  TypeParam solver(6);
  QpSolution<6, 2> first(6);
  ASSERT_EQ(solver.solve(qp, first, SolveBudget{}), SolveStatus::kSuccess);
  Eigen::Matrix<double, 6, 1> measured = qp.initial_state;
  measured[3] = std::numeric_limits<double>::infinity();
  auto sol = marked_solution(6);
  EXPECT_EQ(solver.resolve_with_initial_state(measured, sol, SolveBudget{}),
            SolveStatus::kNonFiniteInput);
  expect_untouched(sol);
}

}  // namespace
}  // namespace hitch::ocp
