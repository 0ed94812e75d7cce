// The OCP solver on the centralized tracking problem: the QP it builds (against the shared
// reference QP), the SQP's optimality, the free initial state, soft bounds and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <vector>

#include "components/ocp/ocp_solver_impl.hpp"
#include "components/ocp/test/ocp_test_problem.hpp"
#include "tests/support/allocation_counter.hpp"

template class hitch::ocp::OcpSolver<hitch::ocp::testing::TrackingProblem>;

namespace hitch::ocp {
namespace {

using testing::reference_parameters;
using testing::reference_settings;
using testing::TrackingProblem;
using Solver = OcpSolver<TrackingProblem>;
constexpr double kDeg = std::numbers::pi / 180.0;

// The vehicle of ocp-qp-active.json: both bodies 1 m off the line y = 0, 20 deg off heading;
// references advance mu v dt = 0.18 m per node along x.
Solver::State offset_state() {
  Solver::State x0;
  x0 << 0, 1, 20 * kDeg, 0, 1, 20 * kDeg;
  return x0;
}

void set_line_reference(Solver& solver) {
  for (int k = 0; k <= solver.horizon(); ++k) {
    solver.set_parameters(k, reference_parameters());
    Solver::StageOutput y = Solver::StageOutput::Zero();
    y(0) = y(3) = 0.18 * k;
    if (k < solver.horizon()) solver.set_stage_reference(k, y);
    if (k == solver.horizon()) solver.set_terminal_reference(y.head<6>());
  }
}

Solver make_solver(const OcpSettings<TrackingProblem>& settings = reference_settings()) {
  Solver solver(model::TractorTrailerModel(), settings);
  set_line_reference(solver);
  EXPECT_EQ(solver.initialize(offset_state(), Solver::Input::Zero()), SolveStatus::kSuccess);
  return solver;
}

template <int R, int C>
Eigen::Matrix<double, R, C> matrix(const nlohmann::json& rows) {
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) m(i, j) = rows.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(j));
  return m;
}
template <int R>
Eigen::Matrix<double, R, 1> vector(const nlohmann::json& values) {
  Eigen::Matrix<double, R, 1> v;
  for (int i = 0; i < R; ++i) v(i) = values.at(static_cast<std::size_t>(i));
  return v;
}

TEST(OcpQpConstructionTest, ZeroInputLinearizationMatchesTheSharedReferenceQp) {
  const char* root = std::getenv("HITCH_SOURCE_DIR");
  std::ifstream file(std::string(root != nullptr ? root : ".") + "/components/ocp/test/ocp_reference_qp_active.json");
  ASSERT_TRUE(file.good());
  const auto reference = nlohmann::json::parse(file);
  Solver solver = make_solver();
  ASSERT_NE(solver.prepare(SolveBudget{}), SolveStatus::kNonFiniteInput);
  const auto& qp = solver.last_qp();
  ASSERT_EQ(qp.horizon(), reference.at("N").get<int>());
  for (int k = 0; k <= 15; ++k) {
    const auto& expected = reference.at("stages").at(static_cast<std::size_t>(k));
    const auto& stage = qp.stages[static_cast<std::size_t>(k)];
    SCOPED_TRACE(k);
    EXPECT_LT((stage.Q - matrix<6, 6>(expected.at("Q"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.q - vector<6>(expected.at("q"))).cwiseAbs().maxCoeff(), 1e-12);
    if (k == 15) continue;
    EXPECT_LT((stage.R - matrix<2, 2>(expected.at("R"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.S - matrix<2, 6>(expected.at("S"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.r - vector<2>(expected.at("r"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.A - matrix<6, 6>(expected.at("A"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.B - matrix<6, 2>(expected.at("B"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.b - vector<6>(expected.at("b"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.lbu - vector<2>(expected.at("lbu"))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((stage.ubu - vector<2>(expected.at("ubu"))).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_TRUE(qp.initial_state_fixed);
}

TEST(OcpRtiTest, FeedbackAtThePredictedStateReturnsTheReferenceQpsFirstInput) {
  Solver solver = make_solver();
  solver.prepare(SolveBudget{});
  const auto feedback = solver.feedback(offset_state(), SolveBudget{});
  EXPECT_EQ(feedback.status, SolveStatus::kSuccess);
  // /work/shared/bench/README.md: u0 = (-12.217, -25.000) deg, delta_i on its bound.
  EXPECT_NEAR(feedback.input(0) / kDeg, -12.217, 1e-3);
  EXPECT_NEAR(feedback.input(1) / kDeg, -25.000, 1e-6);
}

// Objective of the rollout of `inputs` from x0, computed independently of the solver.
double rollout_objective(const std::vector<Solver::Input>& inputs) {
  const auto settings = reference_settings();
  Rk4Integrator<model::TractorTrailerModel> rk4(model::TractorTrailerModel(), settings.interval_s);
  Solver::State x = offset_state();
  double value = 0.0;
  for (int k = 0; k < 15; ++k) {
    Eigen::Matrix<double, 8, 1> residual;
    residual << x, inputs[static_cast<std::size_t>(k)];
    residual(0) -= 0.18 * k;
    residual(3) -= 0.18 * k;
    value += 0.5 * residual.cwiseProduct(settings.stage_weight).dot(residual);
    x = rk4.step(x, inputs[static_cast<std::size_t>(k)], reference_parameters());
  }
  x(0) -= 0.18 * 15;
  x(3) -= 0.18 * 15;
  return value + 0.5 * x.cwiseProduct(settings.terminal_weight).dot(x);
}

TEST(OcpSqpTest, ConvergedSolutionIsContinuousAndNoFeasiblePerturbationImprovesIt) {
  Solver solver = make_solver();
  const auto result = solver.solve_sqp(offset_state(), SqpSettings{});
  ASSERT_EQ(result.status, SolveStatus::kSuccess);
  EXPECT_LT(result.iterations, 15);
  EXPECT_LT(solver.max_shooting_gap(), 1e-10);
  std::vector<Solver::Input> inputs(solver.inputs().begin(), solver.inputs().end());
  EXPECT_NEAR(result.objective, rollout_objective(inputs), 1e-10);
  const auto settings = reference_settings();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    for (int i = 0; i < 2; ++i) {
      for (double delta : {-1e-4, 1e-4}) {
        auto perturbed = inputs;
        perturbed[k](i) = std::clamp(perturbed[k](i) + delta, settings.input_lower(i), settings.input_upper(i));
        // A first-order improvement |g| * 1e-4 with |g| > 1e-6 would exceed 1e-10; an input on its
        // bound (to the IPM's tolerance) may still move by ~1e-9 and change the cost by ~1e-12.
        EXPECT_GE(rollout_objective(perturbed), result.objective - 1e-10) << "node " << k << " input " << i;
      }
    }
  }
}

TEST(OcpSqpTest, RtiFirstStepEqualsTheFirstSqpIterate) {
  Solver rti = make_solver();
  rti.prepare(SolveBudget{});
  const auto feedback = rti.feedback(offset_state(), SolveBudget{});
  Solver sqp = make_solver();
  SqpSettings one;
  one.max_iterations = 1;
  one.qp_budget.tolerance = 1e-8;
  const auto result = sqp.solve_sqp(offset_state(), one);
  EXPECT_EQ(result.iterations, 1);
  EXPECT_LT((feedback.input - result.input).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(OcpPriorTest, FreeInitialStateFollowsAStiffPriorAndLeavesAWeakOne) {
  Solver fixed = make_solver();
  const auto fixed_result = fixed.solve_sqp(offset_state(), SqpSettings{});
  auto settings = reference_settings();
  settings.initial_state_fixed = false;
  Solver stiff = make_solver(settings);
  stiff.set_prior(offset_state(), Solver::State::Constant(1e8));
  const auto stiff_result = stiff.solve_sqp_free(SqpSettings{});
  ASSERT_EQ(stiff_result.status, SolveStatus::kSuccess);
  EXPECT_LT((stiff.states()[0] - offset_state()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((stiff_result.input - fixed_result.input).cwiseAbs().maxCoeff(), 1e-5);

  Solver weak = make_solver(settings);
  weak.set_prior(offset_state(), Solver::State::Constant(1e-3));
  ASSERT_EQ(weak.solve_sqp_free(SqpSettings{}).status, SolveStatus::kSuccess);
  EXPECT_LT(std::abs(weak.states()[0](1)), 0.5);  // the cost pulls the free start towards the line
}

TEST(OcpPriorTest, FullMatrixPriorIsTheDiagonalPriorForADiagonalWeightAndCouplesTheStatesOtherwise) {
  auto settings = reference_settings();
  settings.initial_state_fixed = false;
  const Solver::State weight = Solver::State::Constant(2.0);
  Solver diagonal = make_solver(settings);
  diagonal.set_prior(offset_state(), weight);
  const auto diagonal_result = diagonal.solve_sqp_free(SqpSettings{});
  Solver full = make_solver(settings);
  full.set_full_prior(offset_state(), Eigen::Matrix<double, Solver::NX, Solver::NX>(weight.asDiagonal()));
  const auto full_result = full.solve_sqp_free(SqpSettings{});
  ASSERT_EQ(diagonal_result.status, SolveStatus::kSuccess);
  ASSERT_EQ(full_result.status, SolveStatus::kSuccess);
  EXPECT_LT((full.states()[0] - diagonal.states()[0]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(full_result.objective, diagonal_result.objective, 1e-12 * std::abs(diagonal_result.objective));

  // A stiff prior that ties x_0(0) to x_0(1) (a large weight on their difference only): the
  // solution keeps that difference at the prior's, which no diagonal weight does alone.
  Eigen::Matrix<double, Solver::NX, Solver::NX> coupled = 1e-3 * Eigen::Matrix<double, Solver::NX, Solver::NX>::Identity();
  coupled(0, 0) += 1e8;
  coupled(1, 1) += 1e8;
  coupled(0, 1) -= 1e8;
  coupled(1, 0) -= 1e8;
  Solver tied = make_solver(settings);
  tied.set_full_prior(offset_state(), coupled);
  ASSERT_EQ(tied.solve_sqp_free(SqpSettings{}).status, SolveStatus::kSuccess);
  const Solver::State d = tied.states()[0] - offset_state();
  EXPECT_LT(std::abs(d(0) - d(1)), 1e-6);
  const Solver::State nan_prior = Solver::State::Constant(std::numeric_limits<double>::quiet_NaN());
  Solver rejected = make_solver(settings);
  rejected.set_full_prior(offset_state(), Eigen::Matrix<double, Solver::NX, Solver::NX>(nan_prior.asDiagonal()));
  EXPECT_EQ(rejected.solve_sqp_free(SqpSettings{}).status, SolveStatus::kNonFiniteInput);
}

TEST(OcpSoftBoundTest, ViolatedStateBoundIsPenalisedNotInfeasible) {
  Solver free_solver = make_solver();
  ASSERT_EQ(free_solver.solve_sqp(offset_state(), SqpSettings{}).status, SolveStatus::kSuccess);
  auto settings = reference_settings();
  settings.state_upper(1) = 0.8;  // y_t <= 0.8 m while the vehicle starts at 1 m
  Solver bounded = make_solver(settings);
  const auto result = bounded.solve_sqp(offset_state(), SqpSettings{});
  ASSERT_EQ(result.status, SolveStatus::kSuccess);
  double violation_free = 0.0, violation_bounded = 0.0;
  for (int k = 1; k <= 15; ++k) {
    violation_free += std::max(0.0, free_solver.states()[static_cast<std::size_t>(k)](1) - 0.8);
    violation_bounded += std::max(0.0, bounded.states()[static_cast<std::size_t>(k)](1) - 0.8);
  }
  EXPECT_GT(violation_free, 0.1);
  EXPECT_LT(violation_bounded, 0.5 * violation_free);
}

TEST(OcpBadInputTest, NonFiniteMeasuredStateIsRejectedAndThePlanKept) {
  Solver solver = make_solver();
  solver.prepare(SolveBudget{});
  solver.feedback(offset_state(), SolveBudget{});
  solver.prepare(SolveBudget{});
  const std::vector<Solver::Input> before(solver.inputs().begin(), solver.inputs().end());
  Solver::State bad = offset_state();
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  const auto feedback = solver.feedback(bad, SolveBudget{});
  EXPECT_EQ(feedback.status, SolveStatus::kNonFiniteInput);
  EXPECT_EQ(feedback.input, before[0]);
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_EQ(solver.inputs()[k], before[k]);
}

TEST(OcpBadInputTest, NonFiniteParameterOrReferenceStopsPreparationAndFeedback) {
  Solver solver = make_solver();
  const std::vector<Solver::Input> before(solver.inputs().begin(), solver.inputs().end());
  auto p = reference_parameters();
  p(3) = std::numeric_limits<double>::infinity();
  solver.set_parameters(4, p);
  EXPECT_EQ(solver.prepare(SolveBudget{}), SolveStatus::kNonFiniteInput);
  EXPECT_EQ(solver.feedback(offset_state(), SolveBudget{}).status, SolveStatus::kNonFiniteInput);
  EXPECT_EQ(solver.solve_sqp(offset_state(), SqpSettings{}).status, SolveStatus::kNonFiniteInput);
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_EQ(solver.inputs()[k], before[k]);

  solver.set_parameters(4, reference_parameters());
  solver.set_terminal_reference(Solver::TerminalOutput::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(solver.prepare(SolveBudget{}), SolveStatus::kNonFiniteInput);
}

TEST(OcpRtiTest, PreparationAndFeedbackNeverAllocate) {
  Solver solver = make_solver();
  Rk4Integrator<model::TractorTrailerModel> plant(model::TractorTrailerModel(), 0.2, 4);
  Solver::State x = offset_state();
  solver.prepare(SolveBudget{});
  auto feedback = solver.feedback(x, SolveBudget{});
  std::size_t allocations = 0;
  for (int sample = 0; sample < 5; ++sample) {
    x = plant.step(x, feedback.input, reference_parameters());
    hitch::testing::AllocationCounter counter;
    const SolveStatus prepared = solver.prepare(SolveBudget{});
    feedback = solver.feedback(x, SolveBudget{});
    allocations += counter.allocations();
    EXPECT_EQ(prepared, SolveStatus::kSuccess);
    EXPECT_EQ(feedback.status, SolveStatus::kSuccess);
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(OcpRtiTest, ShiftedPreparationMatchesAColdSolveOfTheSameQpInFewerIterations) {
  // After a feedback, prepare() starts the IPM from the last iterate shifted by one stage;
  // it must land on the same QP solution as a cold start, in fewer iterations.
  Solver solver = make_solver();
  Rk4Integrator<model::TractorTrailerModel> plant(model::TractorTrailerModel(), 0.2, 4);
  Solver::State x = offset_state();
  ASSERT_EQ(solver.prepare(SolveBudget{}), SolveStatus::kSuccess);
  auto feedback = solver.feedback(x, SolveBudget{});
  int shifted_iterations = 0;
  int cold_iterations = 0;
  for (int sample = 0; sample < 8; ++sample) {
    x = plant.step(x, feedback.input, reference_parameters());
    ASSERT_EQ(solver.prepare(SolveBudget{}), SolveStatus::kSuccess);
    const QpSolution<6, 2> shifted = solver.last_qp_solution();
    RiccatiIpmSolver<6, 2> cold_solver(solver.horizon());
    QpSolution<6, 2> cold(solver.horizon());
    ASSERT_EQ(cold_solver.solve(solver.last_qp(), cold, SolveBudget{}), SolveStatus::kSuccess);
    for (std::size_t k = 0; k < cold.x.size(); ++k) {
      EXPECT_LT((shifted.x[k] - cold.x[k]).cwiseAbs().maxCoeff(), 1e-6) << "sample " << sample << " k " << k;
      EXPECT_LT((shifted.u[k] - cold.u[k]).cwiseAbs().maxCoeff(), 1e-6) << "sample " << sample << " k " << k;
    }
    shifted_iterations += shifted.iterations;
    cold_iterations += cold.iterations;
    feedback = solver.feedback(x, SolveBudget{});
    ASSERT_EQ(feedback.status, SolveStatus::kSuccess);
  }
  EXPECT_LT(shifted_iterations, cold_iterations);
}

class FrozenClock final : public SolverClock {
 public:
  std::int64_t now_ns() const noexcept override { return 1000; }
};

TEST(OcpBudgetTest, ExpiredDeadlineReturnsTimeoutWithABoundedFiniteInput) {
  Solver solver = make_solver();
  const FrozenClock clock;
  SolveBudget expired;
  expired.clock = &clock;
  expired.deadline_ns = 0;
  solver.prepare(expired);
  const auto feedback = solver.feedback(offset_state(), expired);
  EXPECT_EQ(feedback.status, SolveStatus::kTimeout);
  EXPECT_TRUE(feedback.input.allFinite());
  EXPECT_LE(feedback.input.cwiseAbs().maxCoeff(), 35 * kDeg + 1e-12);
}

TEST(OcpSettingsTest, RejectsBadDimensionsWeightsAndBounds) {
  EXPECT_EQ(validate(reference_settings()), "");
  auto s = reference_settings();
  s.horizon = 0;
  EXPECT_NE(validate(s).find("horizon"), std::string::npos);
  s = reference_settings();
  s.stage_weight(2) = -1;
  EXPECT_NE(validate(s).find("stage weights"), std::string::npos);
  s = reference_settings();
  s.interval_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(s).find("interval_s"), std::string::npos);
  s = reference_settings();
  s.input_lower(0) = 1.0;
  EXPECT_NE(validate(s).find("input bounds"), std::string::npos);
  s = reference_settings();
  s.slack_quadratic(0) = -1.0;
  EXPECT_NE(validate(s).find("slack"), std::string::npos);
}

}  // namespace
}  // namespace hitch::ocp
