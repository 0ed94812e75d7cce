// The cooperative tractor on the coupled model (CoupledTractorProblem): it closes the loop with
// the independent trailer, never allocates, and predicts the tractor's reaction to the trailer's
// plan that the kinematic cooperative tractor does not.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "components/nmpc/coupled_tractor_problem.hpp"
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

TEST(CoupledTractorNmpcTest, WithTheIndependentTrailerReachesTheLineWithoutAllocating) {
  std::string tractor_error;
  auto tractor = CoupledTractorNmpc::create(NmpcConfig{}, tractor_error);
  std::string trailer_error;
  auto trailer = IndependentTrailerNmpc::create(NmpcConfig{}, trailer_error);
  ASSERT_TRUE(tractor && trailer) << tractor_error << trailer_error;
  const NominalPlant plant(0.2);
  FullState x = offset_start();
  MeasuredSteering measured;
  set_line_references(*tractor, x);
  set_line_references(*trailer, x);
  tractor->reset(x);
  trailer->set_partner_plan(tractor->plan());
  trailer->reset(x.tail<3>());
  std::size_t allocations = 0;
  for (int sample = 0; sample < 150; ++sample) {
    set_line_references(*tractor, x);
    set_line_references(*trailer, x);
    tractor->set_measured_steering(measured);
    trailer->set_measured_steering(measured);
    hitch::testing::AllocationCounter counter;
    tractor->set_partner_plan(trailer->plan(), 1);
    trailer->set_partner_plan(tractor->plan(), 1);
    ASSERT_EQ(tractor->prepare(SolveBudget{}), SolveStatus::kSuccess);
    ASSERT_EQ(trailer->prepare(SolveBudget{}), SolveStatus::kSuccess);
    const auto u1 = tractor->feedback(x, SolveBudget{});
    const auto u2 = trailer->feedback(x.tail<3>(), SolveBudget{});
    if (sample > 0) allocations += counter.allocations();
    ASSERT_EQ(u1.status, SolveStatus::kSuccess);
    ASSERT_EQ(u2.status, SolveStatus::kSuccess);
    measured = {u1.input(0), u2.input(0)};
    x = plant.step(x, u1.input(0), u2.input(0));
  }
  EXPECT_EQ(allocations, 0u);
  // The nominal plant has no drawbar reaction: the coupled model's small bias still settles on the line.
  EXPECT_LT(std::abs(x(1)), 1e-2);  // after 30 s
  EXPECT_LT(std::abs(x(4)), 1e-2);
}

// Both cooperative tractors rolled out with the same (zero) steering from the same state, with
// the trailer's plan: now_rad for now and the next two nodes, then turning_rad. Only the model
// differs.
struct Rollouts {
  std::vector<FullState> coupled, kinematic;
};
Rollouts roll_out(const NmpcConfig& config, double now_rad, double turning_rad, double hitch_angle_rad = 0.0) {
  std::string coupled_error;
  auto coupled = CoupledTractorNmpc::create(config, coupled_error);
  std::string kinematic_error;
  auto kinematic = CooperativeTractorNmpc::create(config, kinematic_error);
  EXPECT_TRUE(coupled && kinematic) << coupled_error << kinematic_error;
  FullState x = FullState::Zero();
  x(3) = -2.4;  // both bodies on the x axis heading east
  x(5) = -hitch_angle_rad;
  NodeSignals signals = testing::nominal_signals();
  signals.hitch_angle_rad = hitch_angle_rad;
  for (int k = 0; k <= config.intervals; ++k) {
    coupled->set_node(k, testing::line_reference(x, k, config.interval_s), signals);
    kinematic->set_node(k, testing::line_reference(x, k, config.interval_s), signals);
  }
  std::vector<Eigen::Matrix<double, 1, 1>> plan(static_cast<std::size_t>(config.intervals) + 1);
  for (std::size_t k = 0; k < plan.size(); ++k) plan[k](0) = k < 3 ? now_rad : turning_rad;
  coupled->set_partner_plan(plan);
  kinematic->set_partner_plan(plan);
  coupled->reset(x);
  kinematic->reset(x);
  const auto a = coupled->predicted_states();
  const auto b = kinematic->predicted_states();
  return {{a.begin(), a.end()}, {b.begin(), b.end()}};
}

TEST(CoupledTractorNmpcTest, ATrailerPlanTurningLeftTurnsThePredictedTractorLeftOfTheKinematicPrediction) {
  const Rollouts r = roll_out(NmpcConfig{}, 0.0, 0.3);
  ASSERT_EQ(r.coupled.size(), r.kinematic.size());
  const std::size_t end = r.coupled.size() - 1;
  EXPECT_NEAR(r.kinematic[end](2), 0.0, 1e-12);  // eq. (1): the trailer never reaches the tractor
  EXPECT_GT(r.coupled[end](2), 1e-3);            // the push's change on the tractor's tail turns it left
}

TEST(CoupledTractorNmpcTest, APlanThatKeepsThePushOfNowPredictsNoReaction) {
  // The trailer steering 0.3 rad now and throughout, the hitch angle where eq. (1)'s trailer does
  // not turn (eta delta_i + beta = 0): its yaw rate, yaw acceleration and drag direction stay as
  // now, and the estimated kappa already holds the push of now (the whole force would turn the
  // predicted tractor as above).
  const NmpcConfig config;
  const double steady_hitch_rad = -testing::nominal_signals().trailer_side_slip * 0.3;
  const Rollouts r = roll_out(config, 0.3, 0.3, steady_hitch_rad);
  for (std::size_t k = 0; k < r.coupled.size(); ++k) {
    EXPECT_LT((r.coupled[k] - r.kinematic[k]).norm(), 1e-12) << "node " << k;
  }
}

TEST(CoupledTractorNmpcTest, TheArticulationsTransientAlongTheTrailersPlanTurnsThePredictedTractor) {
  // The same plan from a straight hitch: the trailer swings out (eq. (1) with the hitch angle
  // propagated) and its yaw acceleration and lagged centripetal share reach the tractor, which
  // the held hitch angle alone misses. Without drag the quasi-static change is zero (the plan
  // holds the steering of now), so the whole difference is the yaw dynamics' force F_a.
  NmpcConfig config;
  config.drawbar.trailer_rolling_resistance_n = 0.0;
  const Rollouts r = roll_out(config, 0.3, 0.3);
  ASSERT_GT(std::abs(r.kinematic.back()(5) - r.kinematic.front()(5)), 0.05);  // the trailer turns
  EXPECT_LT((r.coupled[1] - r.kinematic[1]).norm(), 1e-12);  // F_a is a change from now
  EXPECT_GT(std::abs(r.coupled.back()(2) - r.kinematic.back()(2)), 1e-4);
  // A trailer without yaw inertia or mass has none of it.
  config.drawbar.trailer_mass_kg = 0.0;
  config.drawbar.trailer_yaw_inertia_kg_m2 = 0.0;
  const Rollouts massless = roll_out(config, 0.3, 0.3);
  for (std::size_t k = 0; k < massless.coupled.size(); ++k) {
    EXPECT_LT((massless.coupled[k] - massless.kinematic[k]).norm(), 1e-12) << "node " << k;
  }
}

}  // namespace
}  // namespace hitch::nmpc
