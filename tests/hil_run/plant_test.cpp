#include "hil/plant/paper_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hil/plant/normal_sampler.hpp"
#include "hil/plant/sensors.hpp"

namespace hitch::hil {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

PlantState at_rest_heading_east() {
  PlantState s;
  s.pose << 0.0, 0.0, 0.0, -2.4, 0.0, 0.0;
  s.speed_mps = 1.0;
  return s;
}

TEST(PaperPlantTest, StraightRunAdvancesAtTheSlippedGroundSpeed) {
  PlantSpec slips;
  slips.mu = 0.9;
  PaperPlant plant({}, slips, at_rest_heading_east());
  plant.advance({0.0, 0.0, 1.0}, 10.0);
  // eq. (1): x_t' = mu v cos(theta)
  EXPECT_NEAR(plant.state().pose(0), 9.0, 1e-9);
  EXPECT_NEAR(plant.state().pose(3), -2.4 + 9.0, 1e-9);
  EXPECT_NEAR(plant.state().odometer_m, 9.0, 1e-9);
  EXPECT_NEAR(plant.state().hitch_angle_rad(), 0.0, 1e-12);
}

TEST(PaperPlantTest, SteadyTurnHasTheSideSlippedYawRate) {
  PlantSpec slips;
  slips.mu = 0.9;
  slips.kappa = 0.8;
  PlantState start = at_rest_heading_east();
  start.delta_t_rad = 10.0 * kDeg;
  PaperPlant plant({}, slips, start);
  plant.advance({10.0 * kDeg, 0.0, 1.0}, 1.0);
  const double expected = 0.9 * 1.0 * std::tan(0.8 * 10.0 * kDeg) / 1.4;  // eq. (1), theta'
  EXPECT_NEAR(plant.state().pose(2), expected, 1e-9);
}

TEST(PaperPlantTest, HitchAngleIsTheYawDifference) {
  PlantState start = at_rest_heading_east();
  start.pose(5) = 0.1;
  PaperPlant plant({}, {}, start);
  EXPECT_DOUBLE_EQ(plant.state().hitch_angle_rad(), -0.1);
  plant.advance({0.0, 0.0, 1.0}, 5.0);
  // A trailer behind a tractor on a straight line aligns with it.
  EXPECT_LT(std::abs(plant.state().hitch_angle_rad()), 0.02);
}

TEST(PaperPlantTest, SteeringActuatorIsRateLimitedAndStopsAtTheMechanicalLimit) {
  PaperPlant plant({}, {}, at_rest_heading_east());
  plant.advance({1.0, 1.0, 1.0}, 0.1);
  EXPECT_NEAR(plant.state().delta_t_rad, 0.1 * 40.0 * kDeg, 1e-9);  // 40 deg/s
  plant.advance({1.0, 1.0, 1.0}, 3.0);
  EXPECT_NEAR(plant.state().delta_t_rad, 35.0 * kDeg, 1e-9);
  EXPECT_NEAR(plant.state().delta_i_rad, 25.0 * kDeg, 1e-9);
}

TEST(PaperPlantTest, SlipPatchAppliesByDistanceTravelled) {
  PlantSpec slips;
  slips.mu = 1.0;
  slips.kappa = 0.9;
  slips.slip_patches.push_back({2.0, 4.0, 0.5, std::nullopt, 0.6});
  PaperPlant plant({}, slips, at_rest_heading_east());
  plant.advance({0.0, 0.0, 1.0}, 1.0);
  EXPECT_DOUBLE_EQ(plant.state().mu, 1.0);
  plant.advance({0.0, 0.0, 1.0}, 1.5);
  EXPECT_DOUBLE_EQ(plant.state().mu, 0.5);
  EXPECT_DOUBLE_EQ(plant.state().kappa, 0.9);  // not given by the patch: the field's
  EXPECT_DOUBLE_EQ(plant.state().eta, 0.6);
  plant.advance({0.0, 0.0, 1.0}, 5.0);  // 0.5 m/s inside the patch, then out of it
  EXPECT_DOUBLE_EQ(plant.state().mu, 1.0);
}

TEST(PaperPlantTest, BrakesAtTheAccelerationLimit) {
  PaperPlant plant({}, {}, at_rest_heading_east());
  plant.advance({0.0, 0.0, 0.0}, 1.0);
  EXPECT_NEAR(plant.state().speed_mps, 0.5, 1e-9);
  plant.advance({0.0, 0.0, 0.0}, 3.0);
  EXPECT_LT(plant.state().speed_mps, 0.01);
  EXPECT_GE(plant.state().speed_mps, 0.0);
}

TEST(SensorsTest, AnglesAreQuantizedToOneDegree) {
  EXPECT_DOUBLE_EQ(quantize(0.6 * kDeg, kDeg), kDeg);
  EXPECT_DOUBLE_EQ(quantize(-0.4 * kDeg, kDeg), 0.0);
  Sensors sensors({}, 7);
  PlantState s = at_rest_heading_east();
  s.delta_t_rad = 3.3 * kDeg;
  for (int i = 0; i < 100; ++i) {
    const double reading = sensors.angles_and_speed(s).delta_t_rad / kDeg;
    EXPECT_NEAR(reading, std::round(reading), 1e-9);
  }
}

TEST(SensorsTest, GpsNoiseHasTheScenariosSigma) {
  SensorConfig config;
  config.gps_sigma_m = 0.02;
  Sensors sensors(config, 3);
  const PlantState s = at_rest_heading_east();
  double sum_sq = 0.0;
  constexpr int kFixes = 20000;
  for (int i = 0; i < kFixes; ++i) {
    const double e = sensors.gps(s).tractor_x_m;
    sum_sq += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / kFixes), 0.02, 0.0005);
}

TEST(NormalSamplerTest, SameSeedSameSequenceOtherSeedOther) {
  NormalSampler a(42);
  NormalSampler b(42);
  NormalSampler c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.standard();
    EXPECT_EQ(x, b.standard());
    differs = differs || x != c.standard();
  }
  EXPECT_TRUE(differs);
}

TEST(NormalSamplerTest, HasUnitVarianceAndZeroMean) {
  NormalSampler n(1);
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) {
    const double x = n.standard();
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 0.02);
}

}  // namespace
}  // namespace hitch::hil
