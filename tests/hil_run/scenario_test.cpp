#include "hil/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "hil/plant/rich_plant_config.hpp"
#include "app/hil_run/hil_vehicle.hpp"

namespace hitch::hil {
namespace {

std::string first_error(const std::string& yaml) {
  const auto loaded = load_scenario_text(yaml, "bad.yaml");
  EXPECT_FALSE(loaded.ok());
  return loaded.errors.empty() ? std::string() : loaded.errors.front().to_string();
}

TEST(ScenarioTest, ShippedPaperDefaultLoadsWithThePapersSettings) {
  const std::string root = std::getenv("HITCH_SOURCE_DIR") ? std::getenv("HITCH_SOURCE_DIR") : ".";
  const auto loaded = load_scenario_file(root + "/hil/scenarios/paper-default.yaml");
  ASSERT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front().to_string());
  const Scenario& s = *loaded.scenario;
  EXPECT_EQ(s.name, "paper-default");
  EXPECT_EQ(s.controller, ControllerKind::kCooperative);
  EXPECT_EQ(s.reference, reference::ReferenceMode::kPreview);
  EXPECT_DOUBLE_EQ(s.speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(s.plant.mu, 0.9);
  EXPECT_DOUBLE_EQ(s.plant.kappa, 0.85);
  EXPECT_DOUBLE_EQ(s.plant.eta, 0.9);
  EXPECT_DOUBLE_EQ(s.plant.gps_sigma_m, 0.02);
  ASSERT_EQ(s.plant.slip_patches.size(), 1u);
  EXPECT_EQ(s.segments.size(), 5u);
}

TEST(ScenarioTest, DefaultsFillEveryOptionalKey) {
  const auto loaded = load_scenario_text("name: minimal\n", "minimal.yaml");
  ASSERT_TRUE(loaded.ok());
  const Scenario& s = *loaded.scenario;
  EXPECT_EQ(s.seed, 1u);
  EXPECT_DOUBLE_EQ(s.speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(s.settle_s, 5.0);
  EXPECT_FALSE(s.duration_s.has_value());
  EXPECT_EQ(s.segments.size(), 5u);  // the paper preset
  EXPECT_DOUBLE_EQ(s.corridor_m, 1.0);
}

TEST(ScenarioTest, ExplicitSegmentsBuildThePath) {
  const auto loaded = load_scenario_text(
      "name: l\npath:\n  start: {x_m: 1, y_m: 2, heading_deg: 90}\n  segments:\n    - line: {length_m: 20}\n"
      "    - arc: {radius_m: 10, angle_deg: -90}\n",
      "l.yaml");
  ASSERT_TRUE(loaded.ok());
  ASSERT_EQ(loaded.scenario->segments.size(), 2u);
  EXPECT_EQ(loaded.scenario->segments[1].kind, reference::SegmentKind::kCurve);
  EXPECT_DOUBLE_EQ(loaded.scenario->segments[1].angle_deg, -90.0);
  EXPECT_NEAR(loaded.scenario->path_start.heading_rad, 1.5707963267948966, 1e-15);
}

TEST(ScenarioTest, RejectsNegativeSpeedWithFileLineAndKey) {
  EXPECT_EQ(first_error("name: x\nspeed_mps: -1\n"), "bad.yaml:2: speed_mps: must be > 0");
}

TEST(ScenarioTest, RejectsUnknownKeyWithItsLine) {
  const auto e = first_error("name: x\nplant:\n  mu: 0.9\n  frobnicate: 3\n");
  EXPECT_EQ(e.rfind("bad.yaml:4: plant.frobnicate: unknown key", 0), 0u) << e;
}

TEST(ScenarioTest, RejectsWrongType) {
  EXPECT_EQ(first_error("name: x\nsettle_s: soon\n"), "bad.yaml:2: settle_s: expected number, got 'soon'");
}

TEST(ScenarioTest, RejectsSlipOutsideThePapersBounds) {
  EXPECT_EQ(first_error("name: x\nplant:\n  kappa: 0.1\n"), "bad.yaml:3: plant.kappa: must be >= 0.25");
}

TEST(ScenarioTest, RejectsRadiusBelowTheTractorsTurningLimit) {
  const auto e = first_error(
      "name: x\npath:\n  segments:\n    - line: {length_m: 5}\n    - arc: {radius_m: 1.5, angle_deg: 90}\n");
  EXPECT_EQ(e.rfind("bad.yaml:5: path.segments[1].arc.radius_m:", 0), 0u) << e;
}

TEST(ScenarioTest, RejectsSlipPatchThatEndsBeforeItStarts) {
  const auto e = first_error("name: x\nplant:\n  slip_patches:\n    - {from_m: 50, to_m: 40}\n");
  EXPECT_EQ(e, "bad.yaml:4: plant.slip_patches[0].to_m: must be greater than from_m");
}

TEST(ScenarioTest, RejectsSegmentThatIsBothLineAndArc) {
  const auto e = first_error(
      "name: x\npath:\n  segments:\n    - line: {length_m: 5}\n      arc: {radius_m: 5, angle_deg: 90}\n");
  EXPECT_EQ(e.rfind("bad.yaml:4: path.segments[0]: must hold exactly one of line or arc", 0), 0u) << e;
}

TEST(ScenarioTest, RejectsMissingName) {
  EXPECT_EQ(first_error("seed: 3\n"), "bad.yaml:1: name: required key is missing");
}

TEST(ScenarioTest, ReportsYamlSyntaxErrorsWithTheirLine) {
  const auto e = first_error("name: x\nplant: {mu: 0.9\n");
  EXPECT_EQ(e.rfind("bad.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax"), std::string::npos) << e;
}

TEST(ScenarioTest, PlantKeysReachTheRichPlant) {
  const auto loaded = load_scenario_text(
      "name: rich\nplant:\n  geometry: {drawbar_m: 0.25}\n  steering: {lag_s: 0.1, trailer_rate_deg_s: 20}\n"
      "  drive: {speed_at_full_valve_mps: 3.0}\n  slip_ramp_m: 2\n  slip_undulation: {amplitude: 0, wavelength_m: 8}\n"
      "  slip_loss_per_mps: {mu: 0.01}\n  sensors: {angle_resolution_deg: 0.5, encoder_ticks_per_rev: 2048}\n"
      "  gps: {latency_s: 0.02, rate_hz: 10}\n",
      "rich.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  const RichPlantConfig c = rich_plant_config_from(loaded.scenario->plant, 1);
  EXPECT_DOUBLE_EQ(c.geometry.drawbar_m, 0.25);
  EXPECT_DOUBLE_EQ(c.geometry.rj1_behind_rear_axle_m, 1.1);  // absent: the default
  EXPECT_DOUBLE_EQ(c.tractor_steering.lag_s, 0.1);
  EXPECT_DOUBLE_EQ(c.trailer_steering.lag_s, 0.1);
  EXPECT_DOUBLE_EQ(c.trailer_steering.max_rate_rad_per_s, 20.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(c.tractor_steering.max_rate_rad_per_s, 40.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(c.drive.speed_at_full_valve_mps, 3.0);
  EXPECT_DOUBLE_EQ(c.slip.ramp_m, 2.0);
  EXPECT_DOUBLE_EQ(c.slip.undulation_amplitude, 0.0);
  EXPECT_DOUBLE_EQ(c.slip.undulation_wavelength_m, 8.0);
  EXPECT_DOUBLE_EQ(c.slip.mu_loss_per_mps, 0.01);
  EXPECT_DOUBLE_EQ(c.sensors.angle_resolution_rad, 0.5 * kDegToRad);
  EXPECT_EQ(c.sensors.encoder_ticks_per_rev, 2048u);
  EXPECT_DOUBLE_EQ(c.antennas.latency_s, 0.02);
  EXPECT_DOUBLE_EQ(c.antennas.rate_hz, 10.0);
  EXPECT_STREQ(validate(c), "");
}

TEST(ScenarioTest, RejectsAnUnknownPlantKeyWithItsLine) {
  const auto e = first_error("name: x\nplant:\n  drive:\n    top_speed_mps: 3\n");
  EXPECT_EQ(e.rfind("bad.yaml:4: plant.drive.top_speed_mps:", 0), 0u) << e;
}

TEST(ScenarioTest, RejectsAGpsLatencyOfAWholePeriod) {
  const auto e = first_error("name: x\nplant:\n  gps: {latency_s: 0.1, rate_hz: 10}\n");
  EXPECT_EQ(e.rfind("bad.yaml:3: plant.gps.latency_s: must be shorter than one period", 0), 0u) << e;
}

TEST(ScenarioTest, SupervisorConfigTunesThresholdsOverTheHilsDefaults) {
  const auto loaded =
      load_scenario_text("name: tuned\nsupervisor:\n  corridor_m: 2\n  config:\n    gps: {dropout_s: 0.3, lost_s: 3}\n",
                         "tuned.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  supervisor::SupervisorConfig c;
  std::string error;
  ASSERT_TRUE(app::supervisor_config_for(*loaded.scenario, c, error)) << error;
  EXPECT_DOUBLE_EQ(c.gps.dropout_s, 0.3);
  EXPECT_DOUBLE_EQ(c.gps.lost_s, 3.0);
  EXPECT_DOUBLE_EQ(c.tracking.corridor_m, 0.8 * 2.0);  // the HIL's, from corridor_m
  EXPECT_EQ(c.health.components.size(), 4u);          // the vehicle graph's health components
  EXPECT_EQ(c.can.messages.size(), 4u);
}

TEST(ScenarioTest, RejectsAnInvalidSupervisorConfigWithFileLineAndKey) {
  const auto e = first_error("name: x\nsupervisor:\n  config:\n    gps: {dropout_s: -1}\n");
  EXPECT_EQ(e.rfind("bad.yaml:4: supervisor.config: bad.yaml:4: gps.dropout_s", 0), 0u) << e;
}

// The schema cannot say that lost_s must exceed dropout_s: the vehicle's composition checks it
// when it parses the block, at the line of its section (gps:) in the scenario's file.
TEST(ScenarioTest, SupervisorConfigRelationsAreRefusedWithTheirLineWhenTheVehicleIsBuilt) {
  const auto loaded = load_scenario_text(
      "name: x\nsupervisor:\n  config:\n    gps:\n      dropout_s: 2\n      lost_s: 1\n", "bad.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  supervisor::SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(app::supervisor_config_for(*loaded.scenario, c, error));
  EXPECT_EQ(error, "bad.yaml:4: gps.lost_s must be > gps.dropout_s") << error;
}

}  // namespace
}  // namespace hitch::hil
