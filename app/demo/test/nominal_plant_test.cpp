#include "app/demo/nominal_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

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
  NominalPlantConfig config;
  config.initial = pose(0.0, 0.0);
  std::string error;
  const auto made = NominalPlant::create(config, error);
  ASSERT_TRUE(made) << error;
  NominalPlant& plant = *made;
  plant.advance(Steering::Zero(), 2.0);
  EXPECT_NEAR(plant.state()(0), 0.9 * 2.0, 1e-12);
  EXPECT_NEAR(plant.state()(3), -2.4 + 0.9 * 2.0, 1e-12);
  EXPECT_NEAR(plant.state()(1), 0.0, 1e-15);
  EXPECT_EQ(plant.hitch_angle_rad(), 0.0);
}

// Each refused set-up gives no plant and an error naming the bad setting.
TEST(NominalPlantTest, NonFiniteSetUpIsRejectedNamingTheSetting) {
  const auto refused = [](const NominalPlantConfig& config, const std::string& key) {
    std::string error;
    const bool made = NominalPlant::create(config, error) != nullptr;
    EXPECT_FALSE(made) << key;
    EXPECT_NE(error.find(key), std::string::npos) << "'" << error << "' does not name " << key;
  };
  NominalPlantConfig config;
  config.initial = pose(0.0, 0.0);
  config.initial(1) = std::numeric_limits<double>::quiet_NaN();
  refused(config, "initial");
  config.initial = pose(0.0, 0.0);
  config.step_s = 0.0;
  refused(config, "step_s");
  config.step_s = 0.01;
  config.speed_mps = std::numeric_limits<double>::infinity();
  refused(config, "speed_mps");
}

}  // namespace
}  // namespace hitch::demo
