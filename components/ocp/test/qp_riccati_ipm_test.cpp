// Behaviour of the interior point method on problems whose answer is known independently.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "components/ocp/riccati_ipm.hpp"
#include "components/ocp/sparse_ldl_ipm.hpp"
#include "components/ocp/test/qp_test_problems.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::ocp {
namespace {

using test::kkt_violation;
using test::max_difference;
using test::max_primal_difference;
using test::objective_at;
using test::random_qp;

// Solves an OCP QP without inequalities as one dense KKT system (Eigen, LU): the reference
// for the structured solvers. Unknowns z = (x_0..x_N, u_0..u_{N-1}); multipliers of the
// dynamics rows A x_k + B u_k + b_k - x_{k+1} = 0 (and of x_0 = x_init when fixed).
template <int NX, int NU>
QpSolution<NX, NU> dense_kkt_solve(const OcpQp<NX, NU>& qp) {
  const int n = qp.horizon();
  const int nz = (n + 1) * NX + n * NU;
  const int nc = n * NX + (qp.initial_state_fixed ? NX : 0);
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nz + nc, nz + nc);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nz + nc);
  auto xi = [](int k) { return k * NX; };
  auto ui = [n](int k) { return (n + 1) * NX + k * NU; };
  for (int k = 0; k <= n; ++k) {
    const auto& s = qp.stages[static_cast<std::size_t>(k)];
    kkt.block(xi(k), xi(k), NX, NX) = s.Q;
    rhs.segment(xi(k), NX) = -s.q;
    if (k == n) break;
    kkt.block(ui(k), ui(k), NU, NU) = s.R;
    kkt.block(ui(k), xi(k), NU, NX) = s.S;
    kkt.block(xi(k), ui(k), NX, NU) = s.S.transpose();
    rhs.segment(ui(k), NU) = -s.r;
    const int row = nz + k * NX;
    kkt.block(row, xi(k), NX, NX) = s.A;
    kkt.block(row, ui(k), NX, NU) = s.B;
    kkt.block(row, xi(k + 1), NX, NX) = -Eigen::MatrixXd::Identity(NX, NX);
    rhs.segment(row, NX) = -s.b;
  }
  if (qp.initial_state_fixed) {
    const int row = nz + n * NX;
    kkt.block(row, xi(0), NX, NX) = Eigen::MatrixXd::Identity(NX, NX);
    for (int i = 0; i < NX; ++i) rhs[row + i] = qp.initial_state[i];  // (GCC 12 -Warray-bounds)
  }
  kkt.topRightCorner(nz, nc) = kkt.bottomLeftCorner(nc, nz).transpose();
  const Eigen::VectorXd z = kkt.partialPivLu().solve(rhs);
  QpSolution<NX, NU> sol(n);
  for (int k = 0; k <= n; ++k) {
    sol.x[static_cast<std::size_t>(k)] = z.segment(xi(k), NX);
    if (k < n) {
      sol.u[static_cast<std::size_t>(k)] = z.segment(ui(k), NU);
      sol.pi[static_cast<std::size_t>(k)] = z.segment(nz + k * NX, NX);
    }
  }
  return sol;
}

template <int NX, int NU>
OcpQp<NX, NU> without_bounds(OcpQp<NX, NU> qp) {
  for (auto& s : qp.stages) {
    s.lbu.setConstant(-kInfinity);
    s.ubu.setConstant(std::numeric_limits<double>::infinity());
    s.lbx.setConstant(-std::numeric_limits<double>::infinity());
    s.ubx.setConstant(kInfinity);
  }
  return qp;
}

SolveBudget tight_budget() {
  SolveBudget budget;
  budget.tolerance = 1e-10;
  return budget;
}

TEST(RiccatiIpmTest, UnconstrainedQpMatchesDenseKktSolve) {
  const auto qp = without_bounds(random_qp<6, 2>(12, 7, false));
  RiccatiIpmSolver<6, 2> solver(12);
  QpSolution<6, 2> sol(12);
  ASSERT_EQ(solver.solve(qp, sol, tight_budget()), SolveStatus::kSuccess);
  EXPECT_LE(sol.iterations, 2);  // no inequalities: one Newton step is exact
  EXPECT_LT(max_difference(sol, dense_kkt_solve(qp)), 1e-8);
}

TEST(RiccatiIpmTest, FreeInitialStateWithPriorMatchesDenseKktSolve) {
  auto qp = without_bounds(random_qp<3, 1>(10, 11, false));
  qp.initial_state_fixed = false;
  // The prior ||x_0 - x_prior||^2_W lives in Q_0, q_0 (constant dropped).
  const Eigen::Vector3d x_prior(0.4, -0.2, 1.0);
  const Eigen::Matrix3d weight = Eigen::Vector3d(4.0, 2.0, 1.0).asDiagonal();
  qp.stages[0].Q += weight;
  qp.stages[0].q -= weight * x_prior;
  RiccatiIpmSolver<3, 1> solver(10);
  QpSolution<3, 1> sol(10);
  ASSERT_EQ(solver.solve(qp, sol, tight_budget()), SolveStatus::kSuccess);
  const auto reference = dense_kkt_solve(qp);
  EXPECT_LT(max_difference(sol, reference), 1e-8);
  EXPECT_GT((sol.x[0] - qp.initial_state).norm(), 1e-3);  // x_0 really was free
}

template <template <int, int> class Solver, int NX, int NU>
struct Case {
  using SolverType = Solver<NX, NU>;
  static constexpr int kNx = NX;
  static constexpr int kNu = NU;
};

template <typename C>
class IpmKktTest : public ::testing::Test {};
using KktCases = ::testing::Types<Case<RiccatiIpmSolver, 6, 2>, Case<RiccatiIpmSolver, 3, 1>,
                                  Case<RiccatiIpmSolver, 9, 2>, Case<SparseLdlIpmSolver, 6, 2>,
                                  Case<SparseLdlIpmSolver, 3, 1>, Case<SparseLdlIpmSolver, 9, 2>>;
TYPED_TEST_SUITE(IpmKktTest, KktCases);

TYPED_TEST(IpmKktTest, RandomQpsSatisfyKktConditions) {
  constexpr int kNx = TypeParam::kNx;
  constexpr int kNu = TypeParam::kNu;
  for (const int horizon : {1, 5, 20}) {
    for (const bool state_bounds : {false, true}) {
      for (unsigned seed = 1; seed <= 4; ++seed) {
        const auto qp = random_qp<kNx, kNu>(horizon, seed, state_bounds);
        typename TypeParam::SolverType solver(horizon);
        QpSolution<kNx, kNu> sol(horizon);
        ASSERT_EQ(solver.solve(qp, sol, tight_budget()), SolveStatus::kSuccess)
            << "N=" << horizon << " seed=" << seed << " state bounds=" << state_bounds;
        const auto v = kkt_violation(qp, sol);
        EXPECT_LT(v.stationarity, 1e-8);
        EXPECT_LT(v.dynamics, 1e-8);
        EXPECT_LT(v.primal, 1e-8);
        EXPECT_LT(v.complementarity, 1e-8);
        EXPECT_LT(v.dual_sign, 1e-8);
        EXPECT_NEAR(sol.objective, objective_at(qp, sol), 1e-9 * (1.0 + std::abs(sol.objective)));
        EXPECT_LE(sol.kkt_residual, 1e-10);
      }
    }
  }
}

TYPED_TEST(IpmKktTest, ShiftedStartSolvesTheNextQpToTheKktConditions) {
  // solve_shifted starts from the kept iterate of another QP; whatever that guess is worth,
  // the result must be the new QP's solution, with and without soft state bounds.
  constexpr int kNx = TypeParam::kNx;
  constexpr int kNu = TypeParam::kNu;
  for (const bool state_bounds : {false, true}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto first = random_qp<kNx, kNu>(12, seed, state_bounds);
      const auto next = random_qp<kNx, kNu>(12, seed + 10, state_bounds);
      typename TypeParam::SolverType solver(12);
      QpSolution<kNx, kNu> sol(12);
      ASSERT_EQ(solver.solve(first, sol, tight_budget()), SolveStatus::kSuccess);
      ASSERT_EQ(solver.solve_shifted(next, sol, tight_budget()), SolveStatus::kSuccess)
          << "seed=" << seed << " state bounds=" << state_bounds;
      const auto v = kkt_violation(next, sol);
      EXPECT_LT(v.stationarity, 1e-8);
      EXPECT_LT(v.dynamics, 1e-8);
      EXPECT_LT(v.primal, 1e-8);
      EXPECT_LT(v.complementarity, 1e-8);
      EXPECT_LT(v.dual_sign, 1e-8);
      typename TypeParam::SolverType cold_solver(12);
      QpSolution<kNx, kNu> cold(12);
      ASSERT_EQ(cold_solver.solve(next, cold, tight_budget()), SolveStatus::kSuccess);
      EXPECT_LT(max_primal_difference(sol, cold), 1e-7);
    }
  }
}

TYPED_TEST(IpmKktTest, ShiftedStartWithoutAKeptIterateIsAColdStart) {
  constexpr int kNx = TypeParam::kNx;
  constexpr int kNu = TypeParam::kNu;
  const auto qp = random_qp<kNx, kNu>(8, 5, true);
  typename TypeParam::SolverType shifted_solver(8);
  typename TypeParam::SolverType cold_solver(8);
  QpSolution<kNx, kNu> shifted(8);
  QpSolution<kNx, kNu> cold(8);
  ASSERT_EQ(shifted_solver.solve_shifted(qp, shifted, tight_budget()), SolveStatus::kSuccess);
  ASSERT_EQ(cold_solver.solve(qp, cold, tight_budget()), SolveStatus::kSuccess);
  EXPECT_EQ(shifted.iterations, cold.iterations);
  EXPECT_EQ(max_difference(shifted, cold), 0.0);
}

TYPED_TEST(IpmKktTest, SolveWarmResolveAndShiftedStartDoNotAllocate) {
  constexpr int kNx = TypeParam::kNx;
  constexpr int kNu = TypeParam::kNu;
  const auto qp = random_qp<kNx, kNu>(15, 3, true);
  typename TypeParam::SolverType solver(15);
  QpSolution<kNx, kNu> sol(15);
  const Eigen::Matrix<double, kNx, 1> measured = qp.initial_state * 0.9;
  std::size_t allocations = 0;
  SolveStatus cold = SolveStatus::kMaxIterations;
  SolveStatus warm = SolveStatus::kMaxIterations;
  SolveStatus shifted = SolveStatus::kMaxIterations;
  {
    testing::AllocationCounter counter;
    cold = solver.solve(qp, sol, SolveBudget{});
    solver.prepare_resolve();
    warm = solver.resolve_with_initial_state(measured, sol, SolveBudget{});
    shifted = solver.solve_shifted(qp, sol, SolveBudget{});
    allocations = counter.allocations();
  }
  EXPECT_EQ(cold, SolveStatus::kSuccess);
  EXPECT_EQ(warm, SolveStatus::kSuccess);
  EXPECT_EQ(shifted, SolveStatus::kSuccess);
  EXPECT_EQ(allocations, 0u);
}

TEST(RiccatiIpmTest, SoftStateBoundBeyondReachIsViolatedAndPenalised) {
  // x_{k+1} = x_k + u_k, |u| <= 0.1, x_0 = 0: x_k <= -1 cannot hold for k <= 9.
  OcpQp<3, 1> qp(5);
  for (auto& s : qp.stages) {
    s.Q = Eigen::Matrix3d::Identity() * 0.1;
    s.R(0, 0) = 1.0;
    s.B = Eigen::Vector3d(1.0, 0.0, 0.0);
    s.lbu[0] = -0.1;
    s.ubu[0] = 0.1;
    s.ubx[0] = -1.0;
    s.slack_linear.setConstant(2.0);
    s.slack_quadratic.setConstant(20.0);
  }
  qp.stages[0].ubx[0] = kInfinity;
  RiccatiIpmSolver<3, 1> solver(5);
  QpSolution<3, 1> sol(5);
  ASSERT_EQ(solver.solve(qp, sol, tight_budget()), SolveStatus::kSuccess);
  double penalty = 0.0;
  for (int k = 1; k <= 5; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    EXPECT_NEAR(sol.x[kk][0], -0.1 * k, 1e-8);  // full input towards the bound
    EXPECT_NEAR(sol.slack_upper[kk][0], sol.x[kk][0] + 1.0, 1e-8);
    EXPECT_GT(sol.slack_upper[kk][0], 0.4);
    const double s = sol.slack_upper[kk][0];
    penalty += 2.0 * s + 10.0 * s * s;
  }
  EXPECT_NEAR(sol.objective, objective_at(qp, sol), 1e-9);
  EXPECT_GT(sol.objective, penalty);  // the penalty is part of the reported objective
  EXPECT_LT(kkt_violation(qp, sol).max(), 1e-8);
}

TEST(RiccatiIpmTest, EqualInputBoundsPinTheInput) {
  auto qp = random_qp<6, 2>(8, 5, false);
  qp.stages[2].lbu = Eigen::Vector2d(0.05, -0.1);
  qp.stages[2].ubu = Eigen::Vector2d(0.05, -0.1);
  RiccatiIpmSolver<6, 2> solver(8);
  QpSolution<6, 2> sol(8);
  ASSERT_EQ(solver.solve(qp, sol, tight_budget()), SolveStatus::kSuccess);
  EXPECT_NEAR(sol.u[2][0], 0.05, 1e-9);
  EXPECT_NEAR(sol.u[2][1], -0.1, 1e-9);
  EXPECT_LT(kkt_violation(qp, sol).max(), 1e-8);
}

TEST(RiccatiIpmTest, WarmResolveWithMeasuredStateMatchesColdSolve) {
  // Input bounds only and a small prediction error, as in the RTI feedback phase.
  auto qp = random_qp<6, 2>(15, 9, false);
  RiccatiIpmSolver<6, 2> warm_solver(15);
  QpSolution<6, 2> warm(15);
  ASSERT_EQ(warm_solver.solve(qp, warm, tight_budget()), SolveStatus::kSuccess);
  ASSERT_TRUE(warm_solver.prepare_resolve());
  Eigen::Matrix<double, 6, 1> measured = qp.initial_state;
  measured[0] += 0.002;
  measured[2] -= 0.001;
  ASSERT_EQ(warm_solver.resolve_with_initial_state(measured, warm, tight_budget()),
            SolveStatus::kSuccess);

  auto measured_qp = qp;
  measured_qp.initial_state = measured;
  RiccatiIpmSolver<6, 2> cold_solver(15);
  QpSolution<6, 2> cold(15);
  ASSERT_EQ(cold_solver.solve(measured_qp, cold, tight_budget()), SolveStatus::kSuccess);
  EXPECT_LT(max_difference(warm, cold), 1e-8);
  EXPECT_LT(warm.iterations, cold.iterations);
}

}  // namespace
}  // namespace hitch::ocp
