// The estimator's prior reset as a supervisor fault: an arrival cost the estimator cannot use
// (here a covariance that is not positive definite in floating point) restarts its window
// from the start covariance and counts the reset; the supervisor raises
// estimator_prior_reset, degrades for its hold time and returns to the nominal mode by itself,
// never stopping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "components/nmhe/moving_horizon_estimator.hpp"
#include "components/estimator/estimate_adapter.hpp"
#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {
namespace prior_reset_test {

// The estimator with its default settings; refused settings fail the test with their error.
std::unique_ptr<nmhe::MovingHorizonEstimator> default_estimator() {
  std::string error;
  auto estimator = nmhe::MovingHorizonEstimator::create(nmhe::NmheSettings{}, hitch::model::VehicleGeometry{}, error);
  if (!estimator) throw std::runtime_error("MovingHorizonEstimator::create refused: " + error);
  return estimator;
}

// The estimate after a restart from a covariance that cannot be an arrival cost.
EstimatorInput estimate_after_a_forced_reset(double bad_variance) {
  const auto owned = default_estimator();
  nmhe::MovingHorizonEstimator& estimator = *owned;
  nmhe::NmheVector state;
  state << 2.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.9, 0.9, 0.9;
  nmhe::Covariance covariance = nmhe::Covariance::Identity() * 1e-2;
  covariance(2, 2) = bad_variance;
  EXPECT_TRUE(estimator.initialize(state, covariance, 0.0));
  return to_estimator_input(estimator.estimate(), 1);
}

int raised_count(const SimVehicle& sim, Fault fault) {
  int n = 0;
  for (const auto& e : sim.events) n += e.kind == SupervisorEventKind::kFaultRaised && e.has_fault && e.fault == fault;
  return n;
}

void expect_event_degradation_and_recovery(std::uint64_t resets) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  const Mode nominal = sim.output.mode;
  ASSERT_TRUE(is_tracking(nominal));
  ASSERT_EQ(raised_count(sim, Fault::kEstimatorPriorReset), 0);
  const double reset_s = sim.t_s;
  sim.fault = [resets](SupervisorInputs& in, double) { in.estimator.prior_resets = resets; };
  sim.run(0.5);
  const SupervisorEvent* e = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kEstimatorPriorReset);
  ASSERT_NE(e, nullptr);
  // The event log grows with every step: keep what is needed of the event, not the pointer.
  const double raised_s = e->t_s;
  EXPECT_LE(raised_s - reset_s, 0.02);
  EXPECT_STREQ(e->subject, "estimator");
  EXPECT_EQ(e->value, static_cast<double>(resets));
  EXPECT_EQ(sim.output.mode, Mode::kDecentralized);
  // The count stays where it is: one event per reset, released after its 2 s hold.
  sim.run(3.0);
  EXPECT_EQ(raised_count(sim, Fault::kEstimatorPriorReset), 1);
  EXPECT_EQ(sim.output.mode, nominal);
  EXPECT_EQ(sim.first_mode_change(Mode::kSafeStop), nullptr);
  EXPECT_EQ(sim.first_mode_change(Mode::kStopped), nullptr);
  const SupervisorEvent* released = sim.first_event(SupervisorEventKind::kFaultReleased, Fault::kEstimatorPriorReset);
  ASSERT_NE(released, nullptr);
  EXPECT_NEAR(released->t_s - raised_s, 2.0, 0.05);
  // A second reset is a second event.
  sim.fault = [resets](SupervisorInputs& in, double) { in.estimator.prior_resets = resets + 1; };
  sim.run(0.5);
  EXPECT_EQ(raised_count(sim, Fault::kEstimatorPriorReset), 2);
  EXPECT_EQ(sim.output.mode, Mode::kDecentralized);
}

TEST(PriorResetTest, APriorThatIsNotPositiveDefiniteIsAnEventThatDegradesAndRecoversWithoutAStop) {
  // 1e-24 beside variances of 1e-2: positive in exact arithmetic, below the others' round-off.
  const EstimatorInput reset = estimate_after_a_forced_reset(1e-24);
  ASSERT_EQ(reset.prior_resets, 1u);
  expect_event_degradation_and_recovery(reset.prior_resets);
}

TEST(PriorResetTest, ANonFinitePriorIsAnEventThatDegradesAndRecoversWithoutAStop) {
  const EstimatorInput reset = estimate_after_a_forced_reset(std::numeric_limits<double>::quiet_NaN());
  ASSERT_EQ(reset.prior_resets, 1u);
  expect_event_degradation_and_recovery(reset.prior_resets);
}

TEST(PriorResetTest, AnEstimateWithoutResetsRaisesNothing) {
  const auto owned = default_estimator();
  nmhe::MovingHorizonEstimator& estimator = *owned;
  nmhe::NmheVector state;
  state << 2.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.9, 0.9, 0.9;
  ASSERT_TRUE(estimator.initialize(state, nmhe::Covariance(nmhe::Covariance::Identity() * 1e-2), 0.0));
  EXPECT_EQ(to_estimator_input(estimator.estimate(), 1).prior_resets, 0u);
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(10.0);
  EXPECT_EQ(raised_count(sim, Fault::kEstimatorPriorReset), 0);
}

}  // namespace prior_reset_test
}  // namespace
}  // namespace hitch::supervisor::test
