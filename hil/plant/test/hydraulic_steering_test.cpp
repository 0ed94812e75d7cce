#include "hil/plant/hydraulic_steering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hitch::hil {
namespace {

constexpr double kStep_s = 0.005;

TEST(HydraulicSteeringTest, RateNeverExceedsTheCylindersFlowLimit) {
  const HydraulicSteeringConfig config;
  HydraulicSteering axis(config);
  double max_rate = 0.0;
  for (int i = 0; i < 400; ++i) {
    axis.step(0.5, kStep_s);
    max_rate = std::max(max_rate, std::abs(axis.rate_rad_per_s()));
  }
  EXPECT_LE(max_rate, config.max_rate_rad_per_s + 1e-12);
  EXPECT_GT(max_rate, 0.9 * config.max_rate_rad_per_s);  // a large step saturates the valve
}

TEST(HydraulicSteeringTest, LagsBehindTheReferenceThenSettlesOnIt) {
  HydraulicSteering axis(HydraulicSteeringConfig{});
  axis.step(0.2, kStep_s);
  EXPECT_LT(axis.angle_rad(), 0.01);  // the first 5 ms barely move a lagged cylinder
  for (int i = 0; i < 600; ++i) axis.step(0.2, kStep_s);
  EXPECT_NEAR(axis.angle_rad(), 0.2, 0.002);
}

TEST(HydraulicSteeringTest, ValveCommandsInsideTheDeadBandMoveNothing) {
  HydraulicSteeringConfig config;
  config.ki_per_s2 = 0.0;  // the proportional part alone: kp * 0.001 rad = 0.008 rad/s < 0.01
  HydraulicSteering axis(config);
  for (int i = 0; i < 200; ++i) axis.step(0.001, kStep_s);
  EXPECT_EQ(axis.angle_rad(), 0.0);
}

TEST(HydraulicSteeringTest, StopsAtTheMechanicalStop) {
  HydraulicSteeringConfig config;
  config.stop_rad = 0.3;
  HydraulicSteering axis(config);
  for (int i = 0; i < 1000; ++i) axis.step(1.0, kStep_s);
  EXPECT_DOUBLE_EQ(axis.angle_rad(), 0.3);
}

TEST(HydraulicSteeringTest, StuckActuatorKeepsItsAngle) {
  HydraulicSteering axis(HydraulicSteeringConfig{}, 0.1);
  axis.set_stuck(true);
  for (int i = 0; i < 200; ++i) axis.step(-0.3, kStep_s);
  EXPECT_DOUBLE_EQ(axis.angle_rad(), 0.1);
  EXPECT_EQ(axis.rate_rad_per_s(), 0.0);
}

TEST(HydraulicSteeringTest, NonFiniteReferenceHoldsTheAngle) {
  HydraulicSteering axis(HydraulicSteeringConfig{}, 0.1);
  for (int i = 0; i < 200; ++i) axis.step(std::nan(""), kStep_s);
  EXPECT_NEAR(axis.angle_rad(), 0.1, 1e-12);
}

}  // namespace
}  // namespace hitch::hil
