// The dynamic plant against physics it must respect and against the kinematic plant it must
// reduce to at low speed.
#include "hil/plant/drawbar_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "contracts/path/paper_path.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::hil {
namespace {

constexpr double kGravity = 9.81;

// No slip field variation: what the tests look at comes from the tyres and the drawbar.
RichPlantConfig steady(PlantModel model) {
  RichPlantConfig c;
  c.model = model;
  c.slip.mu = c.slip.kappa = c.slip.eta = 1.0;
  c.slip.undulation_amplitude = 0.0;
  c.slip.mu_loss_per_mps = 0.0;
  c.slip.side_slip_loss_per_mps = 0.0;
  return c;
}

// A valve opening for a wheel speed.
PlantInputs at_speed(const RichPlantConfig& c, double speed_mps, double tractor_rad = 0.0, double trailer_rad = 0.0) {
  return PlantInputs{tractor_rad, trailer_rad, 100.0 * speed_mps / c.drive.speed_at_full_valve_mps, false};
}

double turn_radius(const RichPlantConfig& c, double speed_mps, double steer_rad) {
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  plant.advance(at_speed(c, speed_mps, steer_rad), 40.0);
  // The steady circle of the rear-axle centre: speed over yaw rate.
  const double yaw_rate = plant.dynamic_state().q_dot[2];
  return c.model == PlantModel::kDynamic ? plant.state().slips.mu * plant.state().wheel_speed_mps / yaw_rate
                                         : c.geometry.tractor_wheelbase_m / std::tan(steer_rad);
}

TEST(DrawbarDynamicsTest, StaticLoadsCarryBothBodiesWeight) {
  const RichPlantConfig c = steady(PlantModel::kDynamic);
  const AxleLoads loads = static_axle_loads(c.geometry, c.dynamics);
  const double weight = (c.dynamics.tractor_mass_kg + c.dynamics.trailer_mass_kg) * kGravity;
  EXPECT_NEAR(loads.front_n + loads.rear_n + loads.trailer_n, weight, 1e-9);
  // The trailer's centre of gravity ahead of its axle loads the drawbar: the front axle gives some up.
  EXPECT_LT(loads.front_n, c.dynamics.tractor_mass_kg * kGravity * c.dynamics.tractor_cg_ahead_of_rear_axle_m /
                               c.geometry.tractor_wheelbase_m);
}

TEST(DrawbarDynamicsTest, StraightDriveOnLevelGroundPullsOnlyTheRollingResistance) {
  const RichPlantConfig c = steady(PlantModel::kDynamic);
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  plant.advance(at_speed(c, 1.0), 20.0);
  EXPECT_NEAR(plant.state().y_t_m, 0.0, 1e-9);
  EXPECT_NEAR(plant.state().theta_rad, 0.0, 1e-12);
  EXPECT_NEAR(plant.state().beta_rad, 0.0, 1e-12);
  const DynamicForces f = plant.dynamic_forces();
  const double rolling_n = c.dynamics.trailer_rolling_resistance * static_axle_loads(c.geometry, c.dynamics).trailer_n;
  EXPECT_NEAR(f.drawbar_pull_n, -rolling_n, 0.5);
  EXPECT_NEAR(f.traction_n, rolling_n, 0.5);
  EXPECT_NEAR(f.drawbar_lateral_n, 0.0, 1e-6);
}

TEST(DrawbarDynamicsTest, UphillTheDrawbarCarriesTheTrailersWeightComponent) {
  RichPlantConfig c = steady(PlantModel::kDynamic);
  c.dynamics.grade_deg = 5.0;
  ASSERT_STREQ(validate(c), "");
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  plant.advance(at_speed(c, 1.0), 20.0);
  const DynamicForces f = plant.dynamic_forces();
  const double grade = 5.0 * kDegToRad;
  const double trailer_n = c.dynamics.trailer_mass_kg * kGravity * std::sin(grade) +
                           c.dynamics.trailer_rolling_resistance * static_axle_loads(c.geometry, c.dynamics).trailer_n *
                               std::cos(grade);
  EXPECT_NEAR(f.drawbar_pull_n, -trailer_n, 1.0);
  EXPECT_NEAR(f.traction_n, trailer_n + c.dynamics.tractor_mass_kg * kGravity * std::sin(grade), 1.0);
}

TEST(DrawbarDynamicsTest, OnACrossSlopeTheTyresHoldTheWeightAndTheVehicleCrabsDownhill) {
  RichPlantConfig c = steady(PlantModel::kDynamic);
  c.dynamics.slope_deg = 10.0;  // falls to the left
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  plant.advance(at_speed(c, 1.0), 30.0);
  const DynamicForces f = plant.dynamic_forces();
  const double downhill_n = (c.dynamics.tractor_mass_kg + c.dynamics.trailer_mass_kg) * kGravity * std::sin(10.0 * kDegToRad);
  // The tyres push uphill (to the right of a vehicle heading roughly east) with the weight's component.
  const double tyres_n = f.lateral_n[0] + f.lateral_n[1] + f.lateral_n[2];
  EXPECT_NEAR(-tyres_n, downhill_n, 0.03 * downhill_n);
  // Without steering the wheels roll with slip angles: the vehicle moves to the left, downhill.
  EXPECT_GT(plant.state().y_t_m, 0.1);
}

TEST(DrawbarDynamicsTest, TrailerSteeringTurnsTheTractorOnlyInTheDynamicPlant) {
  for (const PlantModel model : {PlantModel::kKinematic, PlantModel::kDynamic}) {
    const RichPlantConfig c = steady(model);
    TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
    plant.advance(at_speed(c, 1.5), 5.0);
    plant.advance(at_speed(c, 1.5, 0.0, 20.0 * kDegToRad), 5.0);
    if (model == PlantModel::kKinematic) {
      EXPECT_EQ(plant.state().theta_rad, 0.0);
      EXPECT_EQ(plant.paper_view().drawbar_lateral_n, 0.0);
    } else {
      // The drawbar's pull at an angle to the tractor yaws it: a few milliradians, measurable.
      EXPECT_GT(std::abs(plant.state().theta_rad), 5e-4);
      EXPECT_GT(std::abs(plant.dynamic_forces().drawbar_lateral_n), 5.0);
      // The trace's true_drawbar_lateral_n.
      EXPECT_EQ(plant.paper_view().drawbar_lateral_n, plant.dynamic_forces().drawbar_lateral_n);
    }
  }
}

TEST(DrawbarDynamicsTest, SideSlipGrowsWithSpeedAndVanishesSlowly) {
  const double steer = 15.0 * kDegToRad;
  RichPlantConfig without_drag = steady(PlantModel::kDynamic);
  without_drag.dynamics.trailer_rolling_resistance = 0.0;
  const double kinematic = turn_radius(steady(PlantModel::kKinematic), 0.5, steer);
  const double slow = turn_radius(without_drag, 0.3, steer);
  const double fast = turn_radius(without_drag, 2.5, steer);
  EXPECT_NEAR(slow, kinematic, 0.002 * kinematic);
  // The front axle carries less cornering stiffness per load than the rear: understeer.
  EXPECT_GT(fast, slow * 1.01);
}

TEST(DrawbarDynamicsTest, TheTrailersDragMakesTheTractorUndersteer) {
  // The pull at RJ1, behind the rear axle and at the hitch angle to the tractor, loads both
  // axles sideways: the tractor turns wider than its steering says, even slowly.
  const double steer = 15.0 * kDegToRad;
  RichPlantConfig without_drag = steady(PlantModel::kDynamic);
  without_drag.dynamics.trailer_rolling_resistance = 0.0;
  RichPlantConfig heavy_drag = steady(PlantModel::kDynamic);
  heavy_drag.dynamics.trailer_rolling_resistance = 0.15;
  EXPECT_GT(turn_radius(heavy_drag, 0.3, steer), 1.03 * turn_radius(without_drag, 0.3, steer));
}

TEST(DrawbarDynamicsTest, ASoftPatchLetsTheVehicleSlideFurtherDownTheSlope) {
  auto drift = [](double stiffness_scale) {
    RichPlantConfig c = steady(PlantModel::kDynamic);
    c.dynamics.slope_deg = 10.0;
    c.slip.patches.push_back({0.0, 1000.0, std::nullopt, std::nullopt, std::nullopt, 0.5, stiffness_scale});
    TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
    plant.advance(at_speed(c, 1.0), 20.0);
    return plant.state().y_t_m;
  };
  EXPECT_GT(drift(0.5), 1.5 * drift(1.0));
}

TEST(DrawbarDynamicsTest, ValidateRefusesImpossibleParameters) {
  RichPlantConfig c = steady(PlantModel::kDynamic);
  EXPECT_STREQ(validate(c), "");
  c.dynamics.trailer_mass_kg = -1.0;
  EXPECT_STREQ(validate(c), "masses and yaw inertias must be positive");
  c = steady(PlantModel::kDynamic);
  c.dynamics.rear_cornering_stiffness_per_rad = -5.0;
  EXPECT_STREQ(validate(c), "cornering stiffnesses and the relaxation length must be positive");
  c = steady(PlantModel::kDynamic);
  c.dynamics.friction = 2.1;
  EXPECT_STREQ(validate(c), "the friction coefficient must lie in (0, 2]");
  c = steady(PlantModel::kDynamic);
  c.dynamics.grade_deg = 29.0;
  EXPECT_NE(std::string(validate(c)).find("cannot pull the trailer up this grade"), std::string::npos);
}

TEST(DrawbarDynamicsTest, SameInputsGiveBitIdenticalStates) {
  RichPlantConfig c = rich_plant_config_from(PlantSpec{}, 1);
  c.model = PlantModel::kDynamic;
  c.dynamics.slope_deg = 5.0;
  TractorTrailerPlant a(c, 0.0, 0.0, 0.3);
  TractorTrailerPlant b(c, 0.0, 0.0, 0.3);
  for (int i = 0; i < 200; ++i) {
    const PlantInputs u = at_speed(c, 2.0, 0.3 * std::sin(0.05 * i), 0.2 * std::cos(0.03 * i));
    a.advance(u, 0.05);
    b.advance(u, 0.05);
  }
  EXPECT_EQ(std::memcmp(&a.dynamic_state(), &b.dynamic_state(), sizeof(DynamicState)), 0);
}

TEST(DrawbarDynamicsTest, AdvanceDoesNotAllocate) {
  RichPlantConfig c = rich_plant_config_from(PlantSpec{}, 1);
  c.model = PlantModel::kDynamic;
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  testing::AllocationCounter counter;
  plant.advance(at_speed(c, 1.0, 0.1, -0.1), 1.0);
  (void)plant.dynamic_forces();
  EXPECT_EQ(counter.allocations(), 0u);
}

// Pure pursuit of the paper path from the true rear-axle pose, with a slow trailer-steering
// weave on top: the same law on both plants, so any difference is the plants'.
PlantInputs follow(const RichPlantConfig& c, const reference::Path& path, const TractorTrailerPlant& plant,
                   double speed_mps, double& hint_s) {
  const auto& s = plant.state();
  const auto closest = path.closest_near(s.x_t_m, s.y_t_m, hint_s, 5.0);
  hint_s = closest.point.s_m;
  const auto target = path.at(std::min(path.length_m(), hint_s + 2.0));
  const double dx = target.x_m - s.x_t_m;
  const double dy = target.y_m - s.y_t_m;
  const double alpha = std::atan2(dy, dx) - s.theta_rad;
  const double lookahead = std::hypot(dx, dy);
  const double steer = std::atan(2.0 * c.geometry.tractor_wheelbase_m * std::sin(alpha) / lookahead) / s.slips.kappa;
  const double weave = 10.0 * kDegToRad * std::sin(2.0 * std::numbers::pi * s.t_s / 20.0);
  return at_speed(c, speed_mps, steer, weave);
}

TEST(DrawbarDynamicsTest, AtHalfAMetrePerSecondOnHighFrictionItStaysWithinACentimetreOfTheKinematicPlant) {
  PlantSpec spec;
  spec.mu = 0.9;
  spec.kappa = 0.85;
  spec.eta = 0.9;
  spec.slip_patches.push_back({40.0, 60.0, 0.8, 0.75, 0.8, std::nullopt, std::nullopt});
  RichPlantConfig kinematic = rich_plant_config_from(spec, 1);
  RichPlantConfig dynamic = kinematic;
  dynamic.model = PlantModel::kDynamic;
  // Firm, high-friction ground: friction 1 and stiff tyres (three times the default cornering
  // stiffness, road-tyre values). What is left of the difference is the trailer's drag turning
  // the tractor (TheTrailersDragMakesTheTractorUndersteer), inversely proportional to the stiffness.
  dynamic.dynamics.friction = dynamic.slip.friction = 1.0;
  dynamic.slip.stiffness_scale = 3.0;
  const reference::Path path = reference::paper_path();
  TractorTrailerPlant k(kinematic, 0.0, 0.0, 0.0);
  TractorTrailerPlant d(dynamic, 0.0, 0.0, 0.0);
  double hint_k = 0.0;
  double hint_d = 0.0;
  double worst_tractor_m = 0.0;
  double worst_trailer_m = 0.0;
  int steps = 0;
  while (k.state().odometer_m < path.length_m() - 3.0 && steps < 12000) {
    k.advance(follow(kinematic, path, k, 0.5, hint_k), 0.05);
    d.advance(follow(dynamic, path, d, 0.5, hint_d), 0.05);
    const auto ta = k.tractor_antenna();
    const auto tb = d.tractor_antenna();
    const auto ra = k.trailer_antenna();
    const auto rb = d.trailer_antenna();
    worst_tractor_m = std::max(worst_tractor_m, std::hypot(ta.x_m - tb.x_m, ta.y_m - tb.y_m));
    worst_trailer_m = std::max(worst_trailer_m, std::hypot(ra.x_m - rb.x_m, ra.y_m - rb.y_m));
    ++steps;
  }
  EXPECT_GT(k.state().odometer_m, path.length_m() - 3.5);  // the whole path was driven
  EXPECT_LT(worst_tractor_m, 0.01);
  EXPECT_LT(worst_trailer_m, 0.01);
  RecordProperty("worst_tractor_mm", std::to_string(1000.0 * worst_tractor_m));
  RecordProperty("worst_trailer_mm", std::to_string(1000.0 * worst_trailer_m));
  std::printf("dynamic vs kinematic at 0.5 m/s over the paper path: tractor %.2f mm, trailer %.2f mm\n",
              1000.0 * worst_tractor_m, 1000.0 * worst_trailer_m);
}

}  // namespace
}  // namespace hitch::hil
