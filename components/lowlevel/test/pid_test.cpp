#include "components/lowlevel/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tests/support/allocation_counter.hpp"

namespace hitch::lowlevel {
namespace {

PidConfig pi_config(double kp, double ki) {
  PidConfig config;
  config.kp = kp;
  config.ki_per_s = ki;
  config.sample_time_s = 0.1;
  return config;
}

// A loop the test needs; a refused configuration fails the test with its error.
Pid make_pid(const PidConfig& config) {
  std::string error;
  const auto pid = Pid::create(config, error);
  if (!pid) throw std::runtime_error("Pid::create refused: " + error);
  return *pid;
}

TEST(PidTest, ProportionalTermIsKpTimesError) {
  Pid pid = make_pid(pi_config(2.0, 0.0));
  EXPECT_DOUBLE_EQ(pid.step(1.5, 0.5).value, 2.0);
  EXPECT_DOUBLE_EQ(pid.step(0.0, 0.25).value, -0.5);
}

TEST(PidTest, IntegralAccumulatesKiTimesSampleTimeTimesError) {
  Pid pid = make_pid(pi_config(0.0, 3.0));
  pid.step(1.0, 0.0);
  pid.step(1.0, 0.0);
  const LoopOutput out = pid.step(1.0, 0.5);
  EXPECT_NEAR(out.value, 3.0 * 0.1 * (1.0 + 1.0 + 0.5), 1e-15);
  EXPECT_EQ(out.status, LoopStatus::kOk);
}

TEST(PidTest, DerivativeActsOnTheMeasurementNotTheSetpoint) {
  PidConfig config;
  config.kd_s = 0.5;
  config.sample_time_s = 0.1;
  Pid pid = make_pid(config);
  pid.step(0.0, 0.0);
  EXPECT_DOUBLE_EQ(pid.step(10.0, 0.0).value, 0.0);  // setpoint step: no kick
  // Measurement rising at 1 unit/s: D = -kd * 1.
  EXPECT_NEAR(pid.step(10.0, 0.1).value, -0.5, 1e-12);
}

TEST(PidTest, DerivativeFilterSmoothsAMeasurementStep) {
  PidConfig config;
  config.kd_s = 0.5;
  config.derivative_filter_s = 0.1;
  config.sample_time_s = 0.1;
  Pid pid = make_pid(config);
  pid.step(0.0, 0.0);
  // a = 0.5: the unfiltered -5 appears at half strength, then decays by half per sample.
  EXPECT_NEAR(pid.step(0.0, 1.0).value, -2.5, 1e-12);
  EXPECT_NEAR(pid.step(0.0, 1.0).value, -1.25, 1e-12);
}

TEST(PidTest, OutputIsClampedAndReportedAsSaturated) {
  PidConfig config = pi_config(10.0, 0.0);
  config.output_min = -1.0;
  config.output_max = 2.0;
  Pid pid = make_pid(config);
  const LoopOutput high = pid.step(1.0, 0.0);
  EXPECT_EQ(high.value, 2.0);
  EXPECT_EQ(high.status, LoopStatus::kSaturated);
  const LoopOutput low = pid.step(-1.0, 0.0);
  EXPECT_EQ(low.value, -1.0);
  EXPECT_EQ(low.status, LoopStatus::kSaturated);
}

TEST(PidTest, RateLimitBoundsEveryOutputChange) {
  PidConfig config = pi_config(5.0, 1.0);
  config.output_rate_per_s = 2.0;  // 0.2 per 0.1 s sample
  Pid pid = make_pid(config);
  double previous = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double setpoint = (k / 10) % 2 == 0 ? 1.0 : -1.0;
    const LoopOutput out = pid.step(setpoint, 0.0);
    EXPECT_LE(std::abs(out.value - previous), 0.2 + 1e-12) << "sample " << k;
    previous = out.value;
  }
  EXPECT_EQ(make_pid(config).step(1.0, 0.0).status, LoopStatus::kRateLimited);
}

TEST(PidTest, IntegralIsFrozenWhileSaturatedInTheErrorsDirection) {
  PidConfig config = pi_config(1.0, 1.0);
  config.output_max = 1.0;
  Pid pid = make_pid(config);
  for (int k = 0; k < 5; ++k) pid.step(0.5, 0.0);  // not saturated: integral grows
  const double before = pid.integral();
  EXPECT_NEAR(before, 0.25, 1e-12);
  for (int k = 0; k < 100; ++k) pid.step(5.0, 0.0);  // saturated, error positive
  EXPECT_EQ(pid.integral(), before);
  // An error back out of saturation integrates at once.
  pid.step(-1.0, 0.0);
  EXPECT_NEAR(pid.integral(), before - 0.1, 1e-12);
}

TEST(PidTest, BlockedDirectionFreezesOnlyThatDirection) {
  Pid pid = make_pid(pi_config(0.0, 1.0));
  pid.step(1.0, 0.0, +1);
  EXPECT_EQ(pid.integral(), 0.0);
  pid.step(-1.0, 0.0, +1);
  EXPECT_NEAR(pid.integral(), -0.1, 1e-15);
}

TEST(PidTest, NonFiniteInputHoldsTheOutputAndLeavesTheStateUnchanged) {
  Pid pid = make_pid(pi_config(1.0, 2.0));
  Pid twin = make_pid(pi_config(1.0, 2.0));
  pid.step(1.0, 0.2);
  twin.step(1.0, 0.2);
  const double held = pid.output();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [setpoint, measurement] : {std::pair{nan, 0.0}, std::pair{1.0, nan}, std::pair{inf, 0.0}}) {
    const LoopOutput out = pid.step(setpoint, measurement);
    EXPECT_EQ(out.status, LoopStatus::kNonFiniteInput);
    EXPECT_EQ(out.value, held);
  }
  EXPECT_EQ(pid.step(0.7, 0.1).value, twin.step(0.7, 0.1).value);
}

TEST(PidTest, ResetIsBumpless) {
  Pid pid = make_pid(pi_config(1.0, 1.0));
  pid.reset(0.4);
  EXPECT_DOUBLE_EQ(pid.step(0.3, 0.3).value, 0.4);
}

// Each refused configuration gives no loop and an error naming the bad setting.
TEST(PidTest, InvalidConfigurationIsRejectedAtSetUpNamingTheSetting) {
  const auto refused = [](const PidConfig& config, const std::string& key) {
    std::string error;
    const bool made = Pid::create(config, error) != nullptr;
    EXPECT_FALSE(made) << key;
    EXPECT_NE(error.find(key), std::string::npos) << "'" << error << "' does not name " << key;
  };
  PidConfig config = pi_config(1.0, 1.0);
  config.sample_time_s = 0.0;
  refused(config, "sample_time_s");
  refused(pi_config(-1.0, 1.0), "kp");
  refused(pi_config(1.0, std::numeric_limits<double>::quiet_NaN()), "ki_per_s");
  config = pi_config(1.0, 1.0);
  config.kd_s = -0.1;
  refused(config, "kd_s");
  config = pi_config(1.0, 1.0);
  config.output_min = 2.0;
  config.output_max = 1.0;
  refused(config, "output_min");
  config = pi_config(1.0, 1.0);
  config.output_rate_per_s = 0.0;
  refused(config, "output_rate_per_s");

  std::string error = "stale";
  EXPECT_NE(Pid::create(pi_config(1.0, 1.0), error), nullptr);
  EXPECT_TRUE(error.empty()) << error;
}

TEST(PidTest, StepDoesNotAllocate) {
  PidConfig config = pi_config(1.0, 1.0);
  config.kd_s = 0.1;
  config.output_max = 1.0;
  config.output_rate_per_s = 3.0;
  Pid pid = make_pid(config);
  hitch::testing::AllocationCounter counter;
  double sink = 0.0;
  for (int k = 0; k < 1000; ++k) sink += pid.step(std::sin(0.01 * k), 0.1).value;
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hitch::lowlevel
