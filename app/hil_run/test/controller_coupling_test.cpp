// The drawbar coupling the cooperative tractor predicts with, against the dynamic plant it is
// taken from: the same vehicle, and the same lateral drawbar force in sign and size.
#include "app/hil_run/controller_coupling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "components/model/coupled_tractor_model.hpp"
#include "hil/plant/drawbar_dynamics.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"

namespace hitch::hil {
namespace {

constexpr double kGravity = 9.81;

RichPlantConfig steady_dynamic() {
  RichPlantConfig c;
  c.model = PlantModel::kDynamic;
  c.slip.mu = c.slip.kappa = c.slip.eta = 1.0;
  c.slip.undulation_amplitude = 0.0;
  c.slip.mu_loss_per_mps = 0.0;
  c.slip.side_slip_loss_per_mps = 0.0;
  return c;
}

struct Forces {
  double plant_n;
  double model_n;
};

// Both forces at the plant's state after driving `duration_s` with the steering held: the plant's
// from its equations of motion, the model's from the same state, steering and measured speed.
Forces after_turning(const RichPlantConfig& c, double speed_mps, double tractor_rad, double trailer_rad,
                     double duration_s) {
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  plant.advance(PlantInputs{tractor_rad, trailer_rad, 100.0 * speed_mps / c.drive.speed_at_full_valve_mps, false},
                duration_s);
  const RichPlantState& s = plant.state();
  const model::CoupledTractorModel coupled(model::VehicleGeometry{}, app::drawbar_coupling_of(c));
  model::CoupledTractorModel::State x = model::CoupledTractorModel::State::Zero();
  x(2) = s.theta_rad;
  x(5) = plant.trailer_heading_rad();
  model::CoupledTractorModel::Input u;
  u << s.delta_t_rad;
  model::CoupledTractorModel::Parameters p;
  p << s.wheel_speed_mps, s.beta_rad, 1.0, 1.0, 1.0, s.delta_i_rad, 0.0, 0.0;
  return {plant.dynamic_forces().drawbar_lateral_n, coupled.drawbar_lateral_n(x, coupled.freeze(u, p))};
}

TEST(ControllerCouplingTest, TheModelsDefaultsAreTheDefaultPlantsVehicle) {
  const model::DrawbarCoupling plant = app::drawbar_coupling_of(RichPlantConfig{});
  const model::DrawbarCoupling defaults{};
  EXPECT_DOUBLE_EQ(plant.rj1_behind_rear_axle_m, defaults.rj1_behind_rear_axle_m);
  EXPECT_DOUBLE_EQ(plant.rj1_to_trailer_axle_m, defaults.rj1_to_trailer_axle_m);
  EXPECT_DOUBLE_EQ(plant.trailer_mass_kg, defaults.trailer_mass_kg);
  EXPECT_DOUBLE_EQ(plant.trailer_cg_ahead_of_axle_m, defaults.trailer_cg_ahead_of_axle_m);
  EXPECT_NEAR(plant.front_cornering_stiffness_n_per_rad, defaults.front_cornering_stiffness_n_per_rad, 50.0);
  EXPECT_NEAR(plant.rear_cornering_stiffness_n_per_rad, defaults.rear_cornering_stiffness_n_per_rad, 100.0);
  EXPECT_NEAR(plant.trailer_rolling_resistance_n, defaults.trailer_rolling_resistance_n, 1.0);
}

TEST(ControllerCouplingTest, ALoadedTrailerIsPredictedWithItsMassAndItsLoadOnTheTyres) {
  RichPlantConfig loaded;
  loaded.dynamics.trailer_mass_kg = 1600.0;
  const model::DrawbarCoupling light = app::drawbar_coupling_of(RichPlantConfig{});
  const model::DrawbarCoupling heavy = app::drawbar_coupling_of(loaded);
  EXPECT_DOUBLE_EQ(heavy.trailer_mass_kg, 1600.0);
  EXPECT_NEAR(heavy.trailer_rolling_resistance_n, 4.0 * light.trailer_rolling_resistance_n, 1e-9);
  // The drawbar's vertical load moves from the front axle to the rear one.
  EXPECT_LT(heavy.front_cornering_stiffness_n_per_rad, light.front_cornering_stiffness_n_per_rad);
  EXPECT_GT(heavy.rear_cornering_stiffness_n_per_rad, light.rear_cornering_stiffness_n_per_rad);
}

TEST(ControllerCouplingTest, TheModelsDrawbarForceHasThePlantsSignAndSize) {
  struct Case {
    double trailer_mass_kg, speed_mps, tractor_rad, trailer_rad;
  };
  // Slowly on a 5 m circle, where the drag's lateral part makes the force, and at 3 m/s on a 10 m
  // circle, where the trailer's centripetal share takes most of it back; a loaded trailer at both.
  for (const Case k : {Case{400.0, 1.0, 0.28, 0.05}, Case{400.0, 3.0, 0.14, 0.0}, Case{1600.0, 1.0, 0.28, 0.05},
                       Case{1600.0, 3.0, 0.14, 0.0}}) {
    RichPlantConfig c = steady_dynamic();
    c.dynamics.trailer_mass_kg = k.trailer_mass_kg;
    const Forces f = after_turning(c, k.speed_mps, k.tractor_rad, k.trailer_rad, 30.0);
    SCOPED_TRACE(testing::Message() << k.trailer_mass_kg << " kg at " << k.speed_mps << " m/s: plant " << f.plant_n
                                    << " N, model " << f.model_n << " N");
    EXPECT_GT(std::abs(f.plant_n), 10.0);
    EXPECT_GT(f.plant_n * f.model_n, 0.0);
    EXPECT_NEAR(f.model_n, f.plant_n, 0.2 * std::abs(f.plant_n));
  }
}

TEST(ControllerCouplingTest, OnACrossSlopeThePlantAddsThePinsShareOfTheTrailersWeight) {
  // What the model leaves out: it has no slope, so on a 10 deg cross slope the pin's share of the
  // trailer's downhill weight pulls the tractor's tail downhill (to the left) unpredicted.
  RichPlantConfig c = steady_dynamic();
  c.dynamics.slope_deg = 10.0;
  const Forces f = after_turning(c, 1.0, 0.0, 0.0, 30.0);
  const model::DrawbarCoupling d = app::drawbar_coupling_of(c);
  const double pin_share_n = d.trailer_mass_kg * d.trailer_cg_ahead_of_axle_m / d.rj1_to_trailer_axle_m * kGravity *
                             std::sin(10.0 * kDegToRad);
  EXPECT_NEAR(f.plant_n - f.model_n, pin_share_n, 0.15 * pin_share_n);
}

}  // namespace
}  // namespace hitch::hil
