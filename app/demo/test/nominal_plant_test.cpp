#include "app/demo/nominal_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace hitch::demo {
namespace {

State pose(double theta, double psi) {
  State x;
  x << 0.0, 0.0, theta, -2.4, 0.0, psi;
  return x;
}

TEST(NominalPlantTest, HitchAngleIsZeroWhenAlignedAndTheDrawbarLengthBehind) {
  EXPECT_EQ(hitch_angle_rad(pose(0.0, 0.0)), 0.0);
}

TEST(NominalPlantTest, HitchAngleIsTheTractorsYawFromTheDrawbar) {
  // Trailer aligned behind on the x axis, tractor turned by 0.3 rad: beta = 0.3.
  EXPECT_NEAR(hitch_angle_rad(pose(0.3, 0.0)), 0.3, 1e-15);
}

TEST(NominalPlantTest, SidewaysTrailerOffsetTurnsTheDrawbar) {
  State x = pose(0.0, 0.0);
  x(4) = -0.3;  // RJ2 at (-1.1, -0.3): the drawbar points up-left to RJ1
  EXPECT_NEAR(hitch_angle_rad(x), -std::atan2(0.3, 1.1), 1e-15);
}

TEST(NominalPlantTest, HitchAngleIsWrappedAcrossPlusMinusPi) {
  State x;
  x << 0.0, 0.0, 3.1, 2.4, 0.0, -std::numbers::pi;  // driving west, tractor yaw just under pi
  EXPECT_NEAR(hitch_angle_rad(x), 3.1 - std::numbers::pi, 1e-12);
}

TEST(NominalPlantTest, StraightDrivingAdvancesBothBodiesAtSlipScaledSpeed) {
  NominalPlant plant(pose(0.0, 0.0), PlantSlips{}, 1.0);
  plant.advance(Steering::Zero(), 2.0);
  EXPECT_NEAR(plant.state()(0), 0.9 * 2.0, 1e-12);
  EXPECT_NEAR(plant.state()(3), -2.4 + 0.9 * 2.0, 1e-12);
  EXPECT_NEAR(plant.state()(1), 0.0, 1e-15);
  EXPECT_EQ(plant.hitch_angle_rad(), 0.0);
}

TEST(NominalPlantTest, NonFiniteSetUpIsRejected) {
  State x = pose(0.0, 0.0);
  x(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(NominalPlant(x, PlantSlips{}, 1.0), std::invalid_argument);
  EXPECT_THROW(NominalPlant(pose(0.0, 0.0), PlantSlips{}, 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hitch::demo
