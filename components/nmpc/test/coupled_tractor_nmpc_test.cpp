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

TEST(CoupledTractorNmpcTest, ATrailerPlanTurningLeftTurnsThePredictedTractorLeftOfTheKinematicPrediction) {
  std::string coupled_error;
  auto coupled = CoupledTractorNmpc::create(NmpcConfig{}, coupled_error);
  std::string kinematic_error;
  auto kinematic = CooperativeTractorNmpc::create(NmpcConfig{}, kinematic_error);
  ASSERT_TRUE(coupled && kinematic);
  FullState x = FullState::Zero();
  x(3) = -2.4;  // both bodies on the x axis heading east
  set_line_references(*coupled, x);
  set_line_references(*kinematic, x);
  coupled->hold_partner_input(0.3);  // the trailer plans to turn left
  kinematic->hold_partner_input(0.3);
  coupled->reset(x);
  kinematic->reset(x);
  // Both roll out the same (zero) steering from the same state: only the model differs.
  const auto a = coupled->predicted_states();
  const auto b = kinematic->predicted_states();
  ASSERT_EQ(a.size(), b.size());
  const std::size_t end = a.size() - 1;
  EXPECT_NEAR(b[end](2), 0.0, 1e-12);  // eq. (1): the trailer never reaches the tractor
  EXPECT_GT(a[end](2), 1e-3);          // the drawbar's push on the tractor's tail turns it left
}

}  // namespace
}  // namespace hitch::nmpc
