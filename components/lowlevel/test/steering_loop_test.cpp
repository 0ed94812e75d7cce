#include "components/lowlevel/steering_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "components/lowlevel/test/first_order_lag.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::lowlevel {
namespace {

constexpr double kDt_s = 0.01;
constexpr double kActuatorLag_s = 0.2;

// The PI output is the actuator's position command [rad]; ki = kp / tau cancels the actuator's
// pole, so the closed loop is first order with time constant tau / kp = 0.1 s.
SteeringLoopConfig loop_config(double limit_rad) {
  SteeringLoopConfig config;
  config.steering_min_rad = -limit_rad;
  config.steering_max_rad = limit_rad;
  config.pi.kp = 2.0;
  config.pi.ki_per_s = 2.0 / kActuatorLag_s;
  config.pi.output_min = -1.0;
  config.pi.output_max = 1.0;
  config.pi.output_rate_per_s = 4.0;
  config.pi.sample_time_s = kDt_s;
  return config;
}

struct StepResponse {
  double overshoot_rad = 0.0;
  double settling_time_s = 0.0;  // last time outside the 2 % band
  double final_rad = 0.0;
};

StepResponse run_step(SteeringLoop& loop, test::FirstOrderLag& actuator, double reference_rad, double duration_s) {
  StepResponse response;
  const double start_rad = actuator.y;
  const double band_rad = 0.02 * std::abs(reference_rad - start_rad);
  const int steps = static_cast<int>(duration_s / kDt_s);
  for (int k = 0; k < steps; ++k) {
    const double angle = actuator.step(loop.step(reference_rad, actuator.y).command);
    const double beyond = reference_rad > start_rad ? angle - reference_rad : reference_rad - angle;
    response.overshoot_rad = std::max(response.overshoot_rad, beyond);
    if (std::abs(angle - reference_rad) > band_rad) response.settling_time_s = (k + 1) * kDt_s;
  }
  response.final_rad = actuator.y;
  return response;
}

// A loop the test needs; a refused configuration fails the test with its error.
SteeringLoop make_loop(const SteeringLoopConfig& config) {
  std::string error;
  const auto loop = SteeringLoop::create(config, error);
  if (!loop) throw std::runtime_error("SteeringLoop::create refused: " + error);
  return *loop;
}

TEST(SteeringLoopTest, TractorStepSettlesWithinOneSecondWithoutOvershoot) {
  SteeringLoop loop = make_loop(loop_config(kTractorSteeringLimitRad));
  test::FirstOrderLag actuator{1.0, kActuatorLag_s, kDt_s};
  // The rate limit holds the integral back at first; the remainder decays with the actuator's
  // own 0.2 s lag, so 2 % takes about 0.7 s.
  const StepResponse response = run_step(loop, actuator, 0.3, 2.0);
  EXPECT_LT(response.settling_time_s, 1.0);
  EXPECT_LT(response.overshoot_rad, 0.01 * 0.3);
  EXPECT_NEAR(response.final_rad, 0.3, 1e-4);
}

TEST(SteeringLoopTest, TrailerStepBackSettlesWithoutOvershoot) {
  SteeringLoop loop = make_loop(loop_config(kTrailerSteeringLimitRad));
  test::FirstOrderLag actuator{1.0, kActuatorLag_s, kDt_s};
  run_step(loop, actuator, 0.2, 2.0);
  const StepResponse response = run_step(loop, actuator, -0.4, 2.0);
  EXPECT_LT(response.settling_time_s, 1.0);
  EXPECT_LT(response.overshoot_rad, 0.01 * 0.6);
  EXPECT_NEAR(response.final_rad, -0.4, 1e-4);
}

TEST(SteeringLoopTest, RecoversFromWindupAsSoonAsTheReferenceIsReachable) {
  // A weak actuator (gain 0.4) cannot reach 0.5 rad with commands within +-1.
  SteeringLoop loop = make_loop(loop_config(kTractorSteeringLimitRad));
  test::FirstOrderLag actuator{0.4, kActuatorLag_s, kDt_s};
  for (int k = 0; k < 500; ++k) actuator.step(loop.step(0.5, actuator.y).command);
  EXPECT_EQ(loop.pi().output(), 1.0);
  EXPECT_LE(loop.pi().integral(), 1.0);  // frozen at the clamp, not wound up over 5 s
  // Back to a reachable 0.2 rad: the command leaves saturation on the next sample and the
  // angle settles as from an ordinary step.
  const double before = actuator.y;
  const SteeringOutput first = loop.step(0.2, actuator.y);
  actuator.step(first.command);
  EXPECT_LT(first.command, 1.0);
  const StepResponse response = run_step(loop, actuator, 0.2, 3.0);
  EXPECT_LT(response.settling_time_s, 1.0);
  EXPECT_LT(response.overshoot_rad, 0.02 * (before - 0.2));
}

TEST(SteeringLoopTest, CommandRateLimitIsRespected) {
  SteeringLoop loop = make_loop(loop_config(kTractorSteeringLimitRad));
  test::FirstOrderLag actuator{1.0, kActuatorLag_s, kDt_s};
  double previous = 0.0;
  bool limited = false;
  for (int k = 0; k < 300; ++k) {
    const double reference = k < 100 ? 0.6 : (k < 200 ? -0.6 : 0.0);
    const SteeringOutput out = loop.step(reference, actuator.y);
    EXPECT_LE(std::abs(out.command - previous), 4.0 * kDt_s + 1e-12) << "sample " << k;
    limited = limited || out.status == LoopStatus::kRateLimited;
    previous = out.command;
    actuator.step(out.command);
  }
  EXPECT_TRUE(limited);
}

TEST(SteeringLoopTest, ReferenceIsClampedToTheSteeringBounds) {
  SteeringLoop loop = make_loop(loop_config(kTrailerSteeringLimitRad));
  test::FirstOrderLag actuator{1.0, kActuatorLag_s, kDt_s};
  SteeringOutput out;
  for (int k = 0; k < 300; ++k) {
    out = loop.step(1.0, actuator.y);
    actuator.step(out.command);
  }
  EXPECT_TRUE(out.reference_clamped);
  EXPECT_NEAR(actuator.y, kTrailerSteeringLimitRad, 1e-6);
}

TEST(SteeringLoopTest, NonFiniteReferenceOrMeasurementHoldsTheCommand) {
  SteeringLoop loop = make_loop(loop_config(kTractorSteeringLimitRad));
  const double command = loop.step(0.1, 0.0).command;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const SteeringOutput bad_reference = loop.step(nan, 0.0);
  EXPECT_EQ(bad_reference.status, LoopStatus::kNonFiniteInput);
  EXPECT_EQ(bad_reference.command, command);
  const SteeringOutput bad_measurement = loop.step(0.1, nan);
  EXPECT_EQ(bad_measurement.status, LoopStatus::kNonFiniteInput);
  EXPECT_EQ(bad_measurement.command, command);
}

// Each refused configuration gives no loop and an error naming the bad setting.
TEST(SteeringLoopTest, DerivativeGainBadBoundsOrABadPiAreRejectedNamingTheSetting) {
  const auto refused = [](const SteeringLoopConfig& config, const std::string& key) {
    std::string error;
    const bool made = SteeringLoop::create(config, error) != nullptr;
    EXPECT_FALSE(made) << key;
    EXPECT_NE(error.find(key), std::string::npos) << "'" << error << "' does not name " << key;
  };
  SteeringLoopConfig config = loop_config(kTractorSteeringLimitRad);
  config.pi.kd_s = 0.1;
  refused(config, "pi.kd_s");
  config = loop_config(kTractorSteeringLimitRad);
  config.steering_min_rad = 0.7;
  refused(config, "steering_min_rad");
  config = loop_config(kTractorSteeringLimitRad);
  config.steering_max_rad = std::numeric_limits<double>::infinity();
  refused(config, "steering_max_rad");
  config = loop_config(kTractorSteeringLimitRad);
  config.pi.sample_time_s = -0.01;
  refused(config, "pi.sample_time_s");
}

TEST(SteeringLoopTest, IsDeterministicAndDoesNotAllocate) {
  SteeringLoop a = make_loop(loop_config(kTractorSteeringLimitRad));
  SteeringLoop b = make_loop(loop_config(kTractorSteeringLimitRad));
  hitch::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const double reference = 0.5 * std::sin(0.02 * k);
    const double measured = 0.4 * std::sin(0.02 * k - 0.1);
    ASSERT_EQ(a.step(reference, measured).command, b.step(reference, measured).command);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::lowlevel
