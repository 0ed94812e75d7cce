// The dynamic plant reduces to the kinematic one with slips: both plants driven open loop by
// the same recorded input sequence (the stack's commands of a kinematic closed-loop run of the
// paper path at 0.5 m/s), their antenna trajectories compared at every control sample. Open
// loop, any yaw-rate difference integrates into position, so what is left of the gap is the
// dynamic plant's extra physics: the tyres' compliance (inversely proportional to the cornering
// stiffness) and the trailer's drag at the hitch angle, which makes the tractor understeer
// (linear in the rolling resistance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "contracts/path/paper_path.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"

namespace hitch::hil {
namespace {

struct RecordedCommand {
  double t_s = 0.0;
  double tractor_steer_ref_rad = 0.0;
  double trailer_steer_ref_rad = 0.0;
  double wheel_speed_mps = 0.0;
};

std::vector<RecordedCommand> recorded_commands() {
  std::ifstream in(std::string(HITCH_PLANT_TEST_DATA) + "/paper-0.5-kinematic-commands.csv");
  std::vector<RecordedCommand> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;  // comments and the header
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    RecordedCommand row;
    fields >> row.t_s >> row.tractor_steer_ref_rad >> row.trailer_steer_ref_rad >> row.wheel_speed_mps;
    if (fields) rows.push_back(row);
  }
  return rows;
}

// The scenario of the recorded run (tests/hil_run/data/reduction-kinematic.yaml): the paper's
// slips and the heavier-slip patch on the first curve.
RichPlantConfig kinematic_plant() {
  PlantSpec spec;
  spec.mu = 0.9;
  spec.kappa = 0.85;
  spec.eta = 0.9;
  spec.slip_patches.push_back({40.0, 60.0, 0.8, 0.75, 0.8, std::nullopt, std::nullopt});
  return rich_plant_config_from(spec, 1);
}

// The same field for the dynamic plant: friction 1, the cornering stiffness scaled, the given
// trailer rolling resistance.
RichPlantConfig dynamic_plant(double stiffness_scale, double rolling_resistance) {
  RichPlantConfig c = kinematic_plant();
  c.model = PlantModel::kDynamic;
  c.dynamics.friction = c.slip.friction = 1.0;
  c.slip.stiffness_scale = stiffness_scale;
  c.dynamics.trailer_rolling_resistance = rolling_resistance;
  return c;
}

struct Gap {
  double tractor_m = 0.0;
  double trailer_m = 0.0;
  double driven_m = 0.0;
  int samples = 0;
};

// Both plants from the path's start, each recorded command held for its control sample; the
// valve opening is the feed-forward of the next sample's wheel speed, the brake set at rest.
Gap open_loop_gap(const RichPlantConfig& dynamic) {
  const RichPlantConfig kinematic = kinematic_plant();
  const auto commands = recorded_commands();
  const reference::Path path = reference::paper_path();
  const auto start = path.at(0.0);
  TractorTrailerPlant k(kinematic, start.x_m, start.y_m, start.heading_rad);
  TractorTrailerPlant d(dynamic, start.x_m, start.y_m, start.heading_rad);
  Gap gap;
  for (std::size_t i = 0; i + 1 < commands.size(); ++i) {
    const RecordedCommand& now = commands[i];
    const double speed_mps = commands[i + 1].wheel_speed_mps;
    const PlantInputs inputs{now.tractor_steer_ref_rad, now.trailer_steer_ref_rad,
                             100.0 * speed_mps / kinematic.drive.speed_at_full_valve_mps, speed_mps <= 0.0};
    const double hold_s = commands[i + 1].t_s - now.t_s;
    k.advance(inputs, hold_s);
    d.advance(inputs, hold_s);
    const auto tk = k.tractor_antenna();
    const auto td = d.tractor_antenna();
    const auto rk = k.trailer_antenna();
    const auto rd = d.trailer_antenna();
    gap.tractor_m = std::max(gap.tractor_m, std::hypot(tk.x_m - td.x_m, tk.y_m - td.y_m));
    gap.trailer_m = std::max(gap.trailer_m, std::hypot(rk.x_m - rd.x_m, rk.y_m - rd.y_m));
    ++gap.samples;
  }
  gap.driven_m = k.state().odometer_m;
  return gap;
}

TEST(PlantReductionTest, TheRecordedCommandsDriveThePaperPathAtHalfAMetrePerSecond) {
  const auto commands = recorded_commands();
  ASSERT_GT(commands.size(), 1700u) << "tests data missing: " << HITCH_PLANT_TEST_DATA;
  double top_mps = 0.0;
  for (const auto& c : commands) top_mps = std::max(top_mps, c.wheel_speed_mps);
  EXPECT_NEAR(top_mps, 0.5 / 0.9, 0.05);  // wheel speed for 0.5 m/s over the ground at mu 0.9
  const Gap gap = open_loop_gap(kinematic_plant());  // the kinematic plant against itself
  EXPECT_EQ(gap.tractor_m, 0.0);
  EXPECT_EQ(gap.trailer_m, 0.0);
  EXPECT_GT(gap.driven_m, reference::paper_path().length_m() - 3.0);
}

// Low speed, firm high-friction ground (friction 1, ten times the default cornering stiffness,
// no rolling resistance): the dynamic plant's trajectories lie within a centimetre of the
// kinematic plant's over the whole path, open loop.
TEST(PlantReductionTest, OnFirmGroundOpenLoopBothAntennasStayWithinACentimetreOverThePaperPath) {
  const Gap gap = open_loop_gap(dynamic_plant(10.0, 0.0));
  EXPECT_GT(gap.driven_m, reference::paper_path().length_m() - 3.0);
  EXPECT_LT(gap.tractor_m, 0.01);
  EXPECT_LT(gap.trailer_m, 0.01);
  RecordProperty("tractor_mm", std::to_string(1000.0 * gap.tractor_m));
  RecordProperty("trailer_mm", std::to_string(1000.0 * gap.trailer_m));
  std::printf("open loop, firm ground: tractor %.2f mm, trailer %.2f mm over %d samples\n", 1000.0 * gap.tractor_m,
              1000.0 * gap.trailer_m, gap.samples);
}

// The gap is the tyres' compliance: it falls as 1 / cornering stiffness, so the kinematic plant
// is the dynamic plant's limit, not a near miss.
TEST(PlantReductionTest, TheGapFallsAsOneOverTheCorneringStiffness) {
  const double soft = open_loop_gap(dynamic_plant(1.0, 0.0)).tractor_m;
  const double firm = open_loop_gap(dynamic_plant(3.0, 0.0)).tractor_m;
  const double rigid = open_loop_gap(dynamic_plant(10.0, 0.0)).tractor_m;
  EXPECT_NEAR(soft / firm, 3.0, 0.3);
  EXPECT_NEAR(firm / rigid, 10.0 / 3.0, 0.33);
  std::printf("open loop, no drag: tractor %.1f / %.1f / %.1f mm at 1 / 3 / 10 times the stiffness\n",
              1000.0 * soft, 1000.0 * firm, 1000.0 * rigid);
}

// The trailer's drag at the hitch angle turns the tractor out of its curves (an understeer the
// kinematic plant's kappa would have to absorb); open loop it dominates the gap, linear in the
// rolling resistance.
TEST(PlantReductionTest, TheTrailersDragAddsAnUndersteerLinearInItsRollingResistance) {
  const double none = open_loop_gap(dynamic_plant(3.0, 0.0)).tractor_m;
  const double light = open_loop_gap(dynamic_plant(3.0, 0.01)).tractor_m;
  const double heavier = open_loop_gap(dynamic_plant(3.0, 0.02)).tractor_m;
  EXPECT_GT(light, 10.0 * none);
  EXPECT_NEAR((heavier - none) / (light - none), 2.0, 0.2);
  std::printf("open loop, 3 times the stiffness: tractor %.1f / %.1f / %.1f mm at rolling resistance 0 / 0.01 / 0.02\n",
              1000.0 * none, 1000.0 * light, 1000.0 * heavier);
}

}  // namespace
}  // namespace hitch::hil
