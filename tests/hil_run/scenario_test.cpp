#include "hil/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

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

}  // namespace
}  // namespace hitch::hil
