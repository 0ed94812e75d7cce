// The paper's controllers in closed loop on the nominal model (nmpc_scenario.hpp): RTI against
// SQP, tracking, the exchange of plans, and no allocation on the control path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "components/nmpc/decentralized_nmpc.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "components/nmpc/test/nmpc_scenario.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::nmpc {
namespace {

using ocp::SolveBudget;
using ocp::SolveStatus;
using testing::FullState;
using testing::NominalPlant;
using testing::offset_start;
using testing::set_line_references;

std::unique_ptr<CentralizedNmpc> centralized() {
  std::string created_error;
  auto created = CentralizedNmpc::create(NmpcConfig{}, created_error);
  EXPECT_TRUE(created) << created_error;
  return created;
}

// Closed loop of the centralized controller; `sqp` selects full SQP instead of RTI.
FullState run_centralized(int samples, bool sqp) {
  auto controller = centralized();
  const NominalPlant plant(0.2);
  FullState x = offset_start();
  MeasuredSteering measured;
  set_line_references(*controller, x);
  controller->reset(x);
  for (int sample = 0; sample < samples; ++sample) {
    set_line_references(*controller, x);
    controller->set_measured_steering(measured);
    Eigen::Vector2d u;
    if (sqp) {
      ocp::SqpSettings settings;
      settings.shift_first = sample > 0;
      const auto result = controller->solve_sqp(x, settings);
      EXPECT_EQ(result.status, SolveStatus::kSuccess) << "sample " << sample;
      u = result.input;
    } else {
      EXPECT_EQ(controller->prepare(SolveBudget{}), SolveStatus::kSuccess) << "sample " << sample;
      const auto feedback = controller->feedback(x, SolveBudget{});
      EXPECT_EQ(feedback.status, SolveStatus::kSuccess) << "sample " << sample;
      u = feedback.input;
    }
    measured = {u(0), u(1)};
    x = plant.step(x, u(0), u(1));
  }
  return x;
}

TEST(CentralizedNmpcTest, RtiClosedLoopEndsWhereTheSqpClosedLoopEnds) {
  // 12 s = 60 samples from 1 m and 20 deg off. RTI differs from SQP only in the transient
  // (one Gauss-Newton step per sample, warm-started); the difference decays with the tracking
  // error (measured: 2.6 mm along the line, 0.3 mm across it, 3e-4 rad at 12 s; 3e-5 m at
  // 30 s). The bounds leave a factor ~2-3 of margin and stay well under the 2 cm RTK accuracy.
  const FullState rti = run_centralized(60, false);
  const FullState sqp = run_centralized(60, true);
  EXPECT_LT(std::abs(rti(0) - sqp(0)), 6e-3);
  EXPECT_LT(std::abs(rti(3) - sqp(3)), 6e-3);
  EXPECT_LT(std::abs(rti(1) - sqp(1)), 1e-3);
  EXPECT_LT(std::abs(rti(4) - sqp(4)), 1e-3);
  EXPECT_LT(std::abs(rti(2) - sqp(2)), 1e-3);
  EXPECT_LT(std::abs(rti(5) - sqp(5)), 1e-3);
}

TEST(CentralizedNmpcTest, RtiClosedLoopBringsBothBodiesOntoTheLine) {
  const FullState x = run_centralized(150, false);  // 30 s
  EXPECT_LT(std::abs(x(1)), 1e-3);
  EXPECT_LT(std::abs(x(4)), 1e-3);
  EXPECT_LT(std::abs(x(2)), 0.1 * kDegree);
}

TEST(CentralizedNmpcTest, FirstInputSaturatesFromOneMetreOff) {
  auto controller = centralized();
  const FullState x = offset_start();
  set_line_references(*controller, x);
  controller->reset(x);
  controller->prepare(SolveBudget{});
  const auto feedback = controller->feedback(x, SolveBudget{});
  ASSERT_EQ(feedback.status, SolveStatus::kSuccess);
  EXPECT_NEAR(feedback.input(1), -25 * kDegree, 1e-6);  // the trailer's bound is active
  EXPECT_LT(feedback.input(0), 0.0);                      // the tractor turns back to the line
  EXPECT_EQ(controller->plan().size(), 15u);
}

TEST(NmpcBadInputTest, NonFiniteReferenceOrStateKeepsTheLastGoodPlan) {
  auto controller = centralized();
  FullState x = offset_start();
  set_line_references(*controller, x);
  controller->reset(x);
  controller->prepare(SolveBudget{});
  controller->feedback(x, SolveBudget{});
  const std::vector<CentralizedNmpc::Input> plan(controller->plan().begin(), controller->plan().end());

  NodeReference bad;
  bad.trailer_y_m = std::numeric_limits<double>::quiet_NaN();
  controller->set_node(7, bad, testing::nominal_signals());
  EXPECT_EQ(controller->prepare(SolveBudget{}), SolveStatus::kNonFiniteInput);
  EXPECT_EQ(controller->feedback(x, SolveBudget{}).status, SolveStatus::kNonFiniteInput);
  for (std::size_t k = 0; k < plan.size(); ++k) EXPECT_EQ(controller->plan()[k], plan[k]);

  set_line_references(*controller, x);
  NodeSignals slip = testing::nominal_signals();
  slip.tractor_side_slip = std::numeric_limits<double>::infinity();
  controller->set_node(0, testing::line_reference(x, 0, 0.2), slip);
  EXPECT_EQ(controller->prepare(SolveBudget{}), SolveStatus::kNonFiniteInput);

  set_line_references(*controller, x);
  EXPECT_EQ(controller->prepare(SolveBudget{}), SolveStatus::kSuccess);
  x(0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(controller->feedback(x, SolveBudget{}).status, SolveStatus::kNonFiniteInput);
}

TEST(CooperativeTractorNmpcTest, HeldTrailerPlanDrivesThePredictedTrailerYaw) {
  std::string created_error;
  auto created = CooperativeTractorNmpc::create(NmpcConfig{}, created_error);
  ASSERT_TRUE(created) << created_error;
  auto& controller = *created;
  const FullState x = offset_start();
  set_line_references(controller, x);
  const std::vector<Eigen::Matrix<double, 1, 1>> left(15, Eigen::Matrix<double, 1, 1>(0.2));
  controller.set_partner_plan(left);
  controller.reset(x);
  // psi' = mu v / L_i sin(eta delta_i) > 0 for delta_i = 0.2 and delta_t = 0 (eq. 1).
  EXPECT_GT(controller.predicted_states()[15](5), x(5) + 0.3);
}

TEST(IndependentTrailerNmpcTest, ShiftedPartnerPlanHoldsTheNextNodesTractorSteering) {
  std::string created_error;
  auto created = IndependentTrailerNmpc::create(NmpcConfig{}, created_error);
  ASSERT_TRUE(created) << created_error;
  auto& controller = *created;
  std::vector<Eigen::Matrix<double, 1, 1>> plan;
  for (int k = 0; k < 15; ++k) plan.emplace_back(0.01 * k);
  controller.set_partner_plan(plan, 1);
  set_line_references(controller, offset_start());
  controller.reset(offset_start().tail<3>());
  const auto p = controller.solver().parameters();
  for (int k = 0; k <= 15; ++k) {
    EXPECT_DOUBLE_EQ(p[static_cast<std::size_t>(k)](model::kHeldInput), 0.01 * std::min(k + 1, 14)) << k;
  }
}

TEST(DistributedNmpcTest, CooperativeTractorAndIndependentTrailerExchangingPlansReachTheLine) {
  std::string tractor_error;
  auto tractor = CooperativeTractorNmpc::create(NmpcConfig{}, tractor_error);
  std::string trailer_error;
  auto trailer = IndependentTrailerNmpc::create(NmpcConfig{}, trailer_error);
  ASSERT_TRUE(tractor && trailer);
  const NominalPlant plant(0.2);
  FullState x = offset_start();
  MeasuredSteering measured;
  set_line_references(*tractor, x);
  set_line_references(*trailer, x);
  tractor->reset(x);
  trailer->set_partner_plan(tractor->plan());
  trailer->reset(x.tail<3>());
  for (int sample = 0; sample < 150; ++sample) {
    set_line_references(*tractor, x);
    set_line_references(*trailer, x);
    tractor->set_measured_steering(measured);
    trailer->set_measured_steering(measured);
    // Each holds the other's plan of the previous sample, shifted by one node.
    tractor->set_partner_plan(trailer->plan(), 1);
    trailer->set_partner_plan(tractor->plan(), 1);
    ASSERT_EQ(tractor->prepare(SolveBudget{}), SolveStatus::kSuccess);
    ASSERT_EQ(trailer->prepare(SolveBudget{}), SolveStatus::kSuccess);
    const auto u1 = tractor->feedback(x, SolveBudget{});
    const auto u2 = trailer->feedback(x.tail<3>(), SolveBudget{});
    ASSERT_EQ(u1.status, SolveStatus::kSuccess);
    ASSERT_EQ(u2.status, SolveStatus::kSuccess);
    measured = {u1.input(0), u2.input(0)};
    x = plant.step(x, u1.input(0), u2.input(0));
  }
  EXPECT_LT(std::abs(x(1)), 1e-3);  // after 30 s
  EXPECT_LT(std::abs(x(4)), 1e-3);
}

TEST(DecentralizedNmpcTest, TrailerHoldsTheTractorsMeasuredSteeringAtEveryNode) {
  std::string created_error;
  auto created = DecentralizedNmpc::create(NmpcConfig{}, created_error);
  ASSERT_TRUE(created) << created_error;
  auto& controller = *created;
  const FullState x = offset_start();
  set_line_references(controller, x);
  controller.set_measured_steering({0.3, -0.1});
  controller.reset(x);
  for (const auto& p : controller.trailer().solver().parameters()) EXPECT_EQ(p(model::kHeldInput), 0.3);
  ASSERT_EQ(controller.prepare(SolveBudget{}), SolveStatus::kSuccess);
  const auto feedback = controller.feedback(x, SolveBudget{});
  EXPECT_EQ(feedback.status, SolveStatus::kSuccess);
  EXPECT_LE(std::abs(feedback.input(0)), 35 * kDegree + 1e-12);
  EXPECT_LE(std::abs(feedback.input(1)), 25 * kDegree + 1e-12);
}

template <class Prepare, class Feedback>
std::size_t allocations_over_samples(Prepare prepare, Feedback feedback) {
  const NominalPlant plant(0.2);
  FullState x = offset_start();
  Eigen::Vector2d u = feedback(x);
  std::size_t allocations = 0;
  for (int sample = 0; sample < 5; ++sample) {
    x = plant.step(x, u(0), u(1));
    hitch::testing::AllocationCounter counter;
    prepare(x);
    u = feedback(x);
    allocations += counter.allocations();
  }
  return allocations;
}

TEST(NmpcAllocationTest, CentralizedPrepareAndFeedbackNeverAllocate) {
  auto c = centralized();
  set_line_references(*c, offset_start());
  c->reset(offset_start());
  c->prepare(SolveBudget{});
  EXPECT_EQ(allocations_over_samples(
                [&](const FullState& x) {
                  set_line_references(*c, x);
                  EXPECT_EQ(c->prepare(SolveBudget{}), SolveStatus::kSuccess);
                },
                [&](const FullState& x) { return Eigen::Vector2d(c->feedback(x, SolveBudget{}).input); }),
            0u);
}

TEST(NmpcAllocationTest, CooperativeTractorAndIndependentTrailerNeverAllocate) {
  std::string tractor_error;
  auto tractor = CooperativeTractorNmpc::create(NmpcConfig{}, tractor_error);
  std::string trailer_error;
  auto trailer = IndependentTrailerNmpc::create(NmpcConfig{}, trailer_error);
  ASSERT_TRUE(tractor && trailer);
  auto& t1 = *tractor;
  auto& t2 = *trailer;
  set_line_references(t1, offset_start());
  set_line_references(t2, offset_start());
  t1.reset(offset_start());
  t2.reset(offset_start().tail<3>());
  t1.prepare(SolveBudget{});
  t2.prepare(SolveBudget{});
  EXPECT_EQ(allocations_over_samples(
                [&](const FullState& x) {
                  set_line_references(t1, x);
                  set_line_references(t2, x);
                  t1.set_partner_plan(t2.plan(), 1);
                  t2.set_partner_plan(t1.plan(), 1);
                  EXPECT_EQ(t1.prepare(SolveBudget{}), SolveStatus::kSuccess);
                  EXPECT_EQ(t2.prepare(SolveBudget{}), SolveStatus::kSuccess);
                },
                [&](const FullState& x) {
                  return Eigen::Vector2d(t1.feedback(x, SolveBudget{}).input(0),
                                         t2.feedback(x.tail<3>(), SolveBudget{}).input(0));
                }),
            0u);
}

TEST(NmpcAllocationTest, DecentralizedPrepareAndFeedbackNeverAllocate) {
  std::string created_error;
  auto created = DecentralizedNmpc::create(NmpcConfig{}, created_error);
  ASSERT_TRUE(created);
  auto& c = *created;
  set_line_references(c, offset_start());
  c.reset(offset_start());
  c.prepare(SolveBudget{});
  EXPECT_EQ(allocations_over_samples(
                [&](const FullState& x) {
                  set_line_references(c, x);
                  EXPECT_EQ(c.prepare(SolveBudget{}), SolveStatus::kSuccess);
                },
                [&](const FullState& x) { return Eigen::Vector2d(c.feedback(x, SolveBudget{}).input); }),
            0u);
}

}  // namespace
}  // namespace hitch::nmpc
