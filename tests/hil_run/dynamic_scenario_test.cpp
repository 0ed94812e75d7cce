// The scenario's dynamic-plant keys: they reach the plant's configuration, and what is physically
// impossible or out of the drive's reach is refused with file:line: key: message.
#include <gtest/gtest.h>

#include <string>

#include "hil/plant/rich_plant_config.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace dynamic_scenario_local {  // named, not anonymous: unity builds merge this target's files

std::string first_error(const std::string& yaml) {
  const auto loaded = load_scenario_text(yaml, "bad.yaml");
  EXPECT_FALSE(loaded.ok());
  return loaded.errors.empty() ? std::string() : loaded.errors.front().to_string();
}

TEST(DynamicScenarioTest, KinematicIsTheDefaultPlant) {
  const auto loaded = load_scenario_text("name: x\n", "x.yaml");
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(rich_plant_config_from(loaded.scenario->plant, 1).model, PlantModel::kKinematic);
}

TEST(DynamicScenarioTest, DynamicKeysReachThePlant) {
  const auto loaded = load_scenario_text(
      "name: field\nspeed_mps: 3\nplant:\n  model: dynamic\n  slope_deg: 10\n  grade_deg: -2\n"
      "  drive: {speed_at_full_valve_mps: 4}\n"
      "  dynamics: {tractor_mass_kg: 1200, trailer_mass_kg: 600, trailer_rolling_resistance: 0.1}\n"
      "  tyres: {front_cornering_stiffness_per_rad: 4, relaxation_length_m: 0.5, friction: 0.6}\n"
      "  slip_patches:\n    - {from_m: 10, to_m: 20, friction: 0.3, stiffness_scale: 0.5}\n",
      "field.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  const RichPlantConfig c = rich_plant_config_from(loaded.scenario->plant, 1);
  EXPECT_EQ(c.model, PlantModel::kDynamic);
  EXPECT_DOUBLE_EQ(c.dynamics.slope_deg, 10.0);
  EXPECT_DOUBLE_EQ(c.dynamics.grade_deg, -2.0);
  EXPECT_DOUBLE_EQ(c.dynamics.tractor_mass_kg, 1200.0);
  EXPECT_DOUBLE_EQ(c.dynamics.trailer_mass_kg, 600.0);
  EXPECT_DOUBLE_EQ(c.dynamics.trailer_rolling_resistance, 0.1);
  EXPECT_DOUBLE_EQ(c.dynamics.front_cornering_stiffness_per_rad, 4.0);
  EXPECT_DOUBLE_EQ(c.dynamics.rear_cornering_stiffness_per_rad, 6.0);  // absent: the default
  EXPECT_DOUBLE_EQ(c.dynamics.relaxation_length_m, 0.5);
  EXPECT_DOUBLE_EQ(c.slip.friction, 0.6);
  ASSERT_EQ(c.slip.patches.size(), 1u);
  EXPECT_DOUBLE_EQ(*c.slip.patches[0].friction, 0.3);
  EXPECT_DOUBLE_EQ(*c.slip.patches[0].stiffness_scale, 0.5);
  EXPECT_STREQ(validate(c), "");
}

TEST(DynamicScenarioTest, RefusesANegativeMassWithItsLine) {
  const auto e = first_error("name: x\nplant:\n  model: dynamic\n  dynamics:\n    trailer_mass_kg: -400\n");
  EXPECT_EQ(e.rfind("bad.yaml:5: plant.dynamics.trailer_mass_kg: must be > 0", 0), 0u) << e;
}

TEST(DynamicScenarioTest, RefusesANegativeStiffnessWithItsLine) {
  const auto e = first_error("name: x\nplant:\n  tyres: {rear_cornering_stiffness_per_rad: -6}\n");
  EXPECT_EQ(e.rfind("bad.yaml:3: plant.tyres.rear_cornering_stiffness_per_rad: must be > 0", 0), 0u) << e;
}

TEST(DynamicScenarioTest, RefusesAFrictionCoefficientOverTwo) {
  EXPECT_EQ(first_error("name: x\nplant:\n  tyres:\n    friction: 2.5\n").rfind("bad.yaml:4: plant.tyres.friction:", 0), 0u);
  const auto e = first_error("name: x\nplant:\n  slip_patches:\n    - {from_m: 1, to_m: 2, friction: 3}\n");
  EXPECT_EQ(e.rfind("bad.yaml:4: plant.slip_patches[0].friction:", 0), 0u) << e;
}

TEST(DynamicScenarioTest, RefusesAnUnknownPlantModel) {
  const auto e = first_error("name: x\nplant:\n  model: rigid\n");
  EXPECT_EQ(e.rfind("bad.yaml:3: plant.model:", 0), 0u) << e;
}

TEST(DynamicScenarioTest, ReportsASpeedTheDriveCannotReach) {
  const auto e = first_error("name: x\nspeed_mps: 3\n");
  EXPECT_EQ(e, "bad.yaml:2: speed_mps: 3 m/s is more than the drive reaches at full valve (2.5 m/s, "
               "plant.drive.speed_at_full_valve_mps)");
  EXPECT_TRUE(load_scenario_text("name: x\nspeed_mps: 3\nplant:\n  drive: {speed_at_full_valve_mps: 3.5}\n", "ok.yaml").ok());
}

}  // namespace dynamic_scenario_local
}  // namespace hitch::hil
