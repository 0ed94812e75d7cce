// The vehicle graph in HIL runs: the control rate is the deployment's control rate group, and
// a controller that hangs in real time never stops the supervisor or the actuator commands.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "app/hil_run/hil_vehicle.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "hil/run/hil_run.hpp"
#include "hil/scenario/scenario.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::hil {
namespace graph_run_local {  // named, not anonymous: unity builds merge this target's files

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir ? dir : ".";
}

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("hitch_graph_run_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario paper_scenario(const std::string& extra_yaml) {
  std::string text = read_text(source_dir() + "/hil/scenarios/paper-default.yaml") + extra_yaml;
  const auto loaded = load_scenario_text(text, "paper-default.yaml");
  EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.errors.front().to_string());
  return *loaded.scenario;
}

std::size_t tractor_solves(const nlohmann::json& summary) { return summary["solver"]["tractor"]["samples"].get<std::size_t>(); }

TEST(GraphRunTest, ControlRateFollowsTheDeploymentsDivisor) {
  const Scenario scenario = paper_scenario("duration_s: 8\n");
  // The default graph (control_5hz: divisor 20) and the same graph at divisor 10.
  std::string deployment = read_text(source_dir() + "/deployments/hil-lockstep.yaml");
  const std::string group = "{name: control_5hz, divisor: 20, offset: 3}";
  const auto at = deployment.find(group);
  ASSERT_NE(at, std::string::npos);
  deployment.replace(at, group.size(), "{name: control_5hz, divisor: 10, offset: 3}");
  const auto dir = scratch("rate");
  const auto file = dir / "hil-10hz.yaml";
  std::ofstream(file) << deployment;

  RunOptions five_hz;
  five_hz.out_dir = (dir / "five").string();
  const auto a = run_scenario(scenario, five_hz);
  ASSERT_TRUE(a.completed) << a.error;
  RunOptions ten_hz;
  ten_hz.out_dir = (dir / "ten").string();
  ten_hz.deployment = file.string();
  const auto b = run_scenario(scenario, ten_hz);
  ASSERT_TRUE(b.completed) << b.error;
  const std::size_t n5 = tractor_solves(read_json(dir / "five" / "summary.json"));
  const std::size_t n10 = tractor_solves(read_json(dir / "ten" / "summary.json"));
  // 8 s: about 40 solves at 5 Hz and 80 at 10 Hz (less the start-up before the first fixes).
  EXPECT_GE(n5, 36u);
  EXPECT_LE(n5, 41u);
  EXPECT_GE(n10, 2 * n5 - 2);
  EXPECT_LE(n10, 2 * n5 + 2);
}

TEST(GraphRunTest, ADeploymentThatIsNotLockstepIsRefusedForALockstepRun) {
  const Scenario scenario = paper_scenario("duration_s: 6\n");
  const auto dir = scratch("clock");
  RunOptions options;
  options.out_dir = (dir / "out").string();
  options.deployment = source_dir() + "/deployments/hil-realtime-inprocess.yaml";
  const auto outcome = run_scenario(scenario, options);
  EXPECT_FALSE(outcome.completed);
  EXPECT_NE(outcome.error.find("hil-realtime-inprocess.yaml: clock:"), std::string::npos) << outcome.error;
}

// The candump timestamps (s) of one CAN id in can.log.
std::vector<double> frame_times(const std::filesystem::path& can_log, const std::string& id_hex) {
  std::vector<double> times;
  std::ifstream in(can_log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(" " + id_hex + "#") == std::string::npos) continue;
    const auto open = line.find('(');
    const auto close = line.find(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    times.push_back(std::stod(line.substr(open + 1, close - open - 1)));
  }
  return times;
}

TEST(GraphRunTest, RealtimeHungControllerNeverStopsTheCommands) {
  // In real time the solver_overrun hook makes the tractor controller's worker sleep 5 s
  // after its step: a controller that hangs. The run lasts 6 s of wall time.
  const Scenario scenario = paper_scenario(
      "duration_s: 6\nfaults:\n  - {kind: solver_overrun, at_s: 1.5, duration_s: 1.0, extra_ms: 5000, component: tractor}\n");
  const auto dir = scratch("hang");
  RunOptions options;
  options.out_dir = (dir / "out").string();
  options.realtime = true;
  const auto outcome = run_scenario(scenario, options);
  ASSERT_TRUE(outcome.completed) << outcome.error;
  const auto summary = read_json(dir / "out" / "summary.json");
  ASSERT_EQ(summary["faults"].size(), 1u);
  const auto& fault = summary["faults"][0];
  ASSERT_FALSE(fault["detected_at_s"].is_null()) << summary.dump(2);
  // Within the spec's budget: 3 control samples of 0.2 s after the onset.
  EXPECT_LE(fault["detected_at_s"].get<double>(), 1.5 + 0.6 + 0.011) << fault.dump(2);
  bool fell_back = false;
  for (const auto& m : summary["modes"]) {
    if (m["t_s"].get<double>() >= 1.5 && (m["mode"] == "SAFE_STOP" || m["mode"] == "DECENTRALIZED")) fell_back = true;
  }
  EXPECT_TRUE(fell_back) << summary["modes"].dump(2);
  // The tractor's steering command (0x100, every 20 ms) never stopped: no gap over 60 ms
  // between the first command and the end, the hang included.
  const auto times = frame_times(dir / "out" / "can.log", "100");
  ASSERT_GT(times.size(), 100u);
  double worst_gap_s = 0.0;
  for (std::size_t i = 1; i < times.size(); ++i) worst_gap_s = std::max(worst_gap_s, times[i] - times[i - 1]);
  EXPECT_LT(worst_gap_s, 0.06);
  EXPECT_GT(times.back() - times.front(), 5.5);
}

TEST(GraphRunTest, LockstepTicksAllocateNothingOnTheCyclicThreadAfterTheStart) {
  // The graph against the PXI devices and the plant, as in a run; only the vehicle's tick is
  // counted (the cyclic thread: drivers, low-level loops, supervisor, actuator output and the
  // runtime's bookkeeping; the solvers' own allocation tests cover the workers' steps).
  const Scenario scenario = paper_scenario("");
  const reference::Path path(scenario.path_start, scenario.segments);
  can_bus::CanDatabase database;
  std::string error;
  ASSERT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", database, error)) << error;
  const RichPlantConfig plant_config = rich_plant_config_from(scenario.plant, scenario.seed);
  TractorTrailerPlant plant(plant_config, 2.4, 0.0, 0.0);  // the trailer's axle at the path's start
  const auto pxi = pxi::pxi_config_from(plant_config, pxi::PxiTransport::kLockstep, "");
  auto hil = pxi::PxiHil::create(database, pxi, error);
  ASSERT_NE(hil, nullptr) << error;
  VehicleContext context;
  context.scenario = &scenario;
  context.path = &path;
  context.database = &database;
  context.plant = &plant_config;
  context.hil = hil.get();
  context.pxi = &pxi;
  auto vehicle = app::make_hil_vehicle(context, error);
  ASSERT_NE(vehicle, nullptr) << error;
  std::size_t allocations = 0;
  for (std::int64_t k = 0; k < 1500; ++k) {
    const std::int64_t now = k * 10'000'000;
    hil->sense(now, plant);
    {
      testing::AllocationCounter counter;
      vehicle->step(now);
      if (k >= 500) allocations += counter.allocations();
    }
    plant.advance(hil->actuate(now, plant), 0.01);
  }
  EXPECT_TRUE(vehicle->observation().started);
  EXPECT_TRUE(supervisor::is_tracking(vehicle->observation().output.mode));
  EXPECT_EQ(allocations, 0u);
}

}  // namespace graph_run_local
}  // namespace hitch::hil
