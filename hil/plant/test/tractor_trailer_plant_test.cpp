#include "hil/plant/tractor_trailer_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/allocation_counter.hpp"

namespace hitch::hil {
namespace {

// No slip and no slip variation: the geometry alone.
RichPlantConfig ideal() {
  RichPlantConfig c;
  c.slip.mu = c.slip.kappa = c.slip.eta = 1.0;
  c.slip.undulation_amplitude = 0.0;
  c.slip.mu_loss_per_mps = 0.0;
  c.slip.side_slip_loss_per_mps = 0.0;
  return c;
}

double distance(const PlantPoint& a, const PlantPoint& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

PlantInputs drive(double valve_percent, double tractor_rad = 0.0, double trailer_rad = 0.0) {
  return PlantInputs{tractor_rad, trailer_rad, valve_percent, false};
}

TEST(TractorTrailerPlantTest, ConfigFromPlantSpecTakesTheScenariosSlipsAndSigma) {
  PlantSpec spec;
  spec.mu = 0.7;
  spec.eta = 0.8;
  spec.gps_sigma_m = 0.05;
  spec.slip_patches.push_back({5.0, 8.0, 0.5, std::nullopt, std::nullopt, std::nullopt, std::nullopt});
  const RichPlantConfig c = rich_plant_config_from(spec, 42);
  EXPECT_EQ(c.slip.mu, 0.7);
  EXPECT_EQ(c.slip.eta, 0.8);
  ASSERT_EQ(c.slip.patches.size(), 1u);
  EXPECT_EQ(c.antennas.gps_sigma_m, 0.05);
  EXPECT_EQ(c.seed, 42u);
  EXPECT_STREQ(validate(c), "");
}

TEST(TractorTrailerPlantTest, ValidateRefusesSlipOutsideThePapersBounds) {
  RichPlantConfig c;
  c.slip.kappa = 0.1;
  EXPECT_STRNE(validate(c), "");
}

TEST(TractorTrailerPlantTest, ValveOpeningSetsTheSteadySpeed) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0), 5.0);
  EXPECT_NEAR(plant.state().wheel_speed_mps, 1.0, 0.01);  // 40 % of 2.5 m/s
}

TEST(TractorTrailerPlantTest, BrakeStopsAtTheBrakesDeceleration) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0), 5.0);
  PlantInputs brake = drive(40.0);
  brake.brake = true;
  plant.advance(brake, 0.4);
  EXPECT_NEAR(plant.state().wheel_speed_mps, plant.config().drive.speed_at_full_valve_mps * 0.4 - 1.5 * 0.4, 0.02);
  plant.advance(brake, 1.0);
  EXPECT_EQ(plant.state().wheel_speed_mps, 0.0);
}

TEST(TractorTrailerPlantTest, StraightDriveKeepsTheTrailerOnTheTractorsLine) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0), 10.0);
  EXPECT_GT(plant.state().x_t_m, 7.0);
  EXPECT_NEAR(plant.trailer_axle().y_m, 0.0, 1e-9);
  EXPECT_NEAR(plant.state().x_t_m - plant.trailer_axle().x_m, 2.4, 1e-9);  // l + L_i
}

TEST(TractorTrailerPlantTest, GeometryIsReprojectedThroughTheDrawbar) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0, 0.3, 0.2), 8.0);
  const auto& g = plant.config().geometry;
  EXPECT_NEAR(distance(plant.tractor_antenna(), plant.rj1()), g.rj1_behind_rear_axle_m, 1e-12);
  EXPECT_NEAR(distance(plant.rj1(), plant.rj2()), g.drawbar_m, 1e-12);
  EXPECT_NEAR(distance(plant.rj2(), plant.trailer_axle()), g.rj2_to_trailer_axle_m, 1e-12);
}

TEST(TractorTrailerPlantTest, SteadyTurnHasTheBicyclesRadius) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  const double delta = 0.2;
  plant.advance(drive(40.0, delta), 30.0);
  // Yaw rate over the wheel speed is the curvature tan(delta) / L_t once the steering settled.
  const double theta0 = plant.state().theta_rad;
  const double odo0 = plant.state().odometer_m;
  plant.advance(drive(40.0, delta), 5.0);
  const double curvature = (plant.state().theta_rad - theta0) / (plant.state().odometer_m - odo0);
  EXPECT_NEAR(curvature, std::tan(plant.state().delta_t_rad) / 1.4, 1e-6);
  EXPECT_NEAR(plant.state().delta_t_rad, delta, 0.002);
}

TEST(TractorTrailerPlantTest, TrailerSteeringShiftsTheTrailerByTheDrawbarsSine) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  const double delta_i = 25.0 * std::numbers::pi / 180.0;
  plant.advance(drive(40.0, 0.0, delta_i), 40.0);
  // Straight tractor, steady trailer: the paper's 20 cm drawbar limits the shift to d sin(delta_i)
  // (8.5 cm at the 25 deg stop), to the left for a positive angle.
  EXPECT_NEAR(plant.trailer_axle().y_m, 0.20 * std::sin(plant.state().delta_i_rad), 1e-4);
  EXPECT_GT(plant.trailer_axle().y_m, 0.08);
  EXPECT_NEAR(plant.trailer_heading_rad(), 0.0, 1e-4);
  EXPECT_NEAR(plant.state().beta_rad, plant.state().delta_i_rad, 1e-4);
}

TEST(TractorTrailerPlantTest, TrailerSideSlipReducesTheShift) {
  RichPlantConfig c = ideal();
  c.slip.eta = 0.5;
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  const double delta_i = 0.4;
  plant.advance(drive(40.0, 0.0, delta_i), 40.0);
  const double d = plant.state().delta_i_rad;
  // The axle tracks straight with psi = (1 - eta) delta_i: offset d sin(eta delta_i) - L sin((1 - eta) delta_i).
  EXPECT_NEAR(plant.trailer_axle().y_m, 0.20 * std::sin(0.5 * d) - 1.1 * std::sin(0.5 * d), 1e-4);
}

TEST(TractorTrailerPlantTest, WithoutTrailerSteeringItFollowsThePapersTrailerYawRate) {
  // eq. (1) with delta_i = 0, eta = kappa = mu = 1 is exactly this plant's trailer (RJ1 at l
  // behind the rear axle, L_i from RJ1 to the axle): integrate psi' from the plant's own history.
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0, 0.25), 2.0);
  double psi_paper = plant.trailer_heading_rad();
  const double h = plant.config().step_s;
  for (int i = 0; i < 1000; ++i) {
    const auto& s = plant.state();
    const double beta = s.theta_rad - psi_paper;
    const double psi_dot = s.wheel_speed_mps / 1.3 * (std::sin(beta) - 1.1 / 1.4 * std::tan(s.delta_t_rad) * std::cos(beta));
    plant.advance(drive(40.0, 0.25), h);
    psi_paper += h * psi_dot;
  }
  EXPECT_NEAR(plant.trailer_heading_rad(), psi_paper, 5e-3);
}

TEST(TractorTrailerPlantTest, EncoderTicksCountTheRolledDistance) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0), 10.0);
  const double tick_m = 2.0 * std::numbers::pi * 0.45 / 1024.0;
  EXPECT_EQ(plant.left_encoder_ticks(), static_cast<std::int64_t>(std::floor(plant.state().left_wheel_m / tick_m)));
  EXPECT_NEAR(static_cast<double>(plant.left_encoder_ticks()) * tick_m, plant.state().odometer_m, tick_m);
  EXPECT_EQ(plant.left_encoder_ticks(), plant.right_encoder_ticks());
}

TEST(TractorTrailerPlantTest, OuterWheelRollsFurtherInATurn) {
  TractorTrailerPlant plant(ideal(), 0.0, 0.0, 0.0);
  plant.advance(drive(40.0, 0.3), 10.0);
  EXPECT_GT(plant.right_encoder_ticks(), plant.left_encoder_ticks() + 100);  // left turn
}

TEST(TractorTrailerPlantTest, LongitudinalSlipShortensTheGroundDistance) {
  RichPlantConfig c = ideal();
  c.slip.mu = 0.8;
  TractorTrailerPlant plant(c, 0.0, 0.0, 0.0);
  plant.advance(drive(40.0), 10.0);
  EXPECT_NEAR(plant.state().odometer_m, 0.8 * plant.state().left_wheel_m, 1e-9);
}

TEST(TractorTrailerPlantTest, AdvanceDoesNotAllocate) {
  TractorTrailerPlant plant(rich_plant_config_from(PlantSpec{}, 1), 0.0, 0.0, 0.0);
  testing::AllocationCounter counter;
  plant.advance(drive(40.0, 0.1, -0.1), 1.0);
  (void)plant.paper_view();
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::hil
