#include "components/lowlevel/speed_cascade.hpp"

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

constexpr double kCascadeDt_s = 0.01;

// Test plant: valve voltage moves the pedal (0.1 travel per volt, lag 0.1 s); the pedal sets
// the hydrostat's speed (3 m/s at full travel, lag 1 s).
struct Drivetrain {
  test::FirstOrderLag pedal{0.1, 0.1, kCascadeDt_s};
  test::FirstOrderLag speed{3.0, 1.0, kCascadeDt_s};
  void step(double valve_voltage_v) {
    pedal.step(valve_voltage_v);
    speed.step(pedal.y);
  }
};

SpeedCascadeConfig cascade_config(double valve_max_v = 10.0) {
  SpeedCascadeConfig config;
  config.speed.kp = 1.0;
  config.speed.ki_per_s = 1.0;  // cancels the 1 s speed lag
  config.speed.kd_s = 0.02;
  config.speed.derivative_filter_s = 0.05;
  config.speed.output_min = 0.0;
  config.speed.output_max = 1.0;
  config.speed.sample_time_s = kCascadeDt_s;
  config.pedal.kp = 20.0;
  config.pedal.ki_per_s = 200.0;  // cancels the 0.1 s pedal lag
  config.pedal.output_min = -10.0;
  config.pedal.output_max = valve_max_v;
  config.pedal.output_rate_per_s = 200.0;
  config.pedal.sample_time_s = kCascadeDt_s;
  return config;
}

struct Response {
  double overshoot_mps = 0.0;
  double settling_time_s = 0.0;
  double pedal_min = 1e9, pedal_max = -1e9, voltage_min = 1e9, voltage_max = -1e9;
};

Response run(SpeedCascade& cascade, Drivetrain& plant, double reference_mps, double duration_s) {
  Response response;
  const double start = plant.speed.y;
  const double band = 0.02 * std::abs(reference_mps - start);
  const int steps = static_cast<int>(duration_s / kCascadeDt_s);
  for (int k = 0; k < steps; ++k) {
    const SpeedCascadeOutput out = cascade.step(reference_mps, plant.speed.y, plant.pedal.y);
    plant.step(out.valve_voltage_v);
    response.pedal_min = std::min(response.pedal_min, out.pedal_reference);
    response.pedal_max = std::max(response.pedal_max, out.pedal_reference);
    response.voltage_min = std::min(response.voltage_min, out.valve_voltage_v);
    response.voltage_max = std::max(response.voltage_max, out.valve_voltage_v);
    const double beyond = reference_mps > start ? plant.speed.y - reference_mps : reference_mps - plant.speed.y;
    response.overshoot_mps = std::max(response.overshoot_mps, beyond);
    if (std::abs(plant.speed.y - reference_mps) > band) response.settling_time_s = (k + 1) * kCascadeDt_s;
  }
  return response;
}

// A cascade the test needs; a refused configuration fails the test with its error.
SpeedCascade make_cascade(const SpeedCascadeConfig& config) {
  std::string error;
  const auto cascade = SpeedCascade::create(config, error);
  if (!cascade) throw std::runtime_error("SpeedCascade::create refused: " + error);
  return *cascade;
}

TEST(SpeedCascadeTest, SpeedStepToOneMetrePerSecondSettlesWithinTwoSeconds) {
  SpeedCascade cascade = make_cascade(cascade_config());
  Drivetrain plant;
  const Response response = run(cascade, plant, 1.0, 6.0);
  EXPECT_LT(response.settling_time_s, 2.0);
  EXPECT_LT(response.overshoot_mps, 0.02);
  EXPECT_NEAR(plant.speed.y, 1.0, 1e-4);
  EXPECT_NEAR(plant.pedal.y, 1.0 / 3.0, 1e-3);
}

TEST(SpeedCascadeTest, PedalAndValveStayWithinTheirLimits) {
  SpeedCascade cascade = make_cascade(cascade_config());
  Drivetrain plant;
  Response response = run(cascade, plant, 2.5, 5.0);
  const Response down = run(cascade, plant, 0.0, 5.0);
  EXPECT_GE(std::min(response.pedal_min, down.pedal_min), 0.0);
  EXPECT_LE(std::max(response.pedal_max, down.pedal_max), 1.0);
  EXPECT_GE(std::min(response.voltage_min, down.voltage_min), -10.0);
  EXPECT_LE(std::max(response.voltage_max, down.voltage_max), 10.0);
}

TEST(SpeedCascadeTest, DoesNotWindUpAgainstAValveLimit) {
  // The valve cannot exceed 2 V: pedal 0.2 at most, 0.6 m/s at most, while 1 m/s is asked for
  // 10 s. Unprotected, the speed integral would reach 4 (ki 1/s * 0.4 m/s * 10 s) and hold the
  // pedal at its limit for seconds after the reference drops; here the clamped valve blocks the
  // outer integration, so the integral stays below the 0.2 the valve can deliver.
  SpeedCascade cascade = make_cascade(cascade_config(2.0));
  Drivetrain plant;
  run(cascade, plant, 1.0, 10.0);
  EXPECT_NEAR(plant.speed.y, 0.6, 1e-3);
  EXPECT_LE(cascade.speed_loop().integral(), 0.2);
  // Reachable 0.4 m/s: the pedal reference leaves its limit on the first sample. The integral
  // then has to grow from below to the 0.133 the new speed needs, which shows as an undershoot.
  const SpeedCascadeOutput first = cascade.step(0.4, plant.speed.y, plant.pedal.y);
  plant.step(first.valve_voltage_v);
  EXPECT_LT(first.pedal_reference, 0.2);
  const Response response = run(cascade, plant, 0.4, 8.0);
  EXPECT_LT(response.settling_time_s, 5.0);
  EXPECT_LT(response.overshoot_mps, 0.1);
  EXPECT_NEAR(plant.speed.y, 0.4, 1e-3);
}

TEST(SpeedCascadeTest, NonFiniteInputHoldsBothOutputs) {
  SpeedCascade cascade = make_cascade(cascade_config());
  const SpeedCascadeOutput good = cascade.step(1.0, 0.0, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const SpeedCascadeOutput& out : {cascade.step(nan, 0.0, 0.0), cascade.step(1.0, nan, 0.0), cascade.step(1.0, 0.0, nan)}) {
    EXPECT_EQ(out.speed_status, LoopStatus::kNonFiniteInput);
    EXPECT_EQ(out.pedal_status, LoopStatus::kNonFiniteInput);
    EXPECT_EQ(out.pedal_reference, good.pedal_reference);
    EXPECT_EQ(out.valve_voltage_v, good.valve_voltage_v);
  }
}

// Each refused configuration gives no cascade and an error naming the bad setting.
TEST(SpeedCascadeTest, DifferentSampleTimesOrABadLoopAreRejectedNamingTheSetting) {
  const auto refused = [](const SpeedCascadeConfig& config, const std::string& key) {
    std::string error;
    const bool made = SpeedCascade::create(config, error) != nullptr;
    EXPECT_FALSE(made) << key;
    EXPECT_NE(error.find(key), std::string::npos) << "'" << error << "' does not name " << key;
  };
  SpeedCascadeConfig config = cascade_config();
  config.pedal.sample_time_s = 0.005;
  refused(config, "pedal.sample_time_s");
  config = cascade_config();
  config.speed.kp = -1.0;
  refused(config, "speed.kp");
  config = cascade_config();
  config.pedal.output_rate_per_s = 0.0;
  refused(config, "pedal.output_rate_per_s");
}

TEST(SpeedCascadeTest, StepDoesNotAllocate) {
  SpeedCascade cascade = make_cascade(cascade_config());
  Drivetrain plant;
  hitch::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) plant.step(cascade.step(1.0, plant.speed.y, plant.pedal.y).valve_voltage_v);
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::lowlevel
