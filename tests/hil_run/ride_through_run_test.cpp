// The availability contract (hil-interface.md, "Availability") in the HIL, one fault kind at a
// time: at the edge of its ride-through range the run finishes the path without an operator
// (summary.json availability.finished_path), just past it the run stops safely.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "hil/run/hil_run.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace {
namespace ride_through_run {

// A 25 m line: about 28 s at the planned 0.9 m/s ground speed, longer while degraded.
constexpr const char* kLine = "path:\n  segments:\n    - line: {length_m: 25}\nsettle_s: 2\n";

std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / ("hitch_ride_through_" + std::to_string(::getpid()));
}

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(scratch_root()); }
};
const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

struct EdgeCase {
  const char* name;
  const char* fault;  // one line of `faults:`
  bool finishes;      // true: at the edge of the ride-through range; false: just past it
};

nlohmann::json run_case(const EdgeCase& c) {
  const std::string text = std::string("name: ") + c.name + "\n" + kLine + "faults:\n  - " + c.fault + "\n";
  const auto loaded = load_scenario_text(text, std::string(c.name) + ".yaml");
  EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front().to_string());
  if (!loaded.ok()) return {};
  const auto dir = scratch_root() / c.name;
  RunOptions options;
  options.out_dir = dir.string();
  const auto outcome = run_scenario(*loaded.scenario, options);
  EXPECT_TRUE(outcome.completed) << outcome.error;
  if (!outcome.completed) return {};
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

class RideThroughRunTest : public ::testing::TestWithParam<EdgeCase> {};

TEST_P(RideThroughRunTest, FinishesAtTheEdgeAndStopsSafelyPastIt) {
  const EdgeCase& c = GetParam();
  const nlohmann::json s = run_case(c);
  ASSERT_TRUE(s.contains("availability")) << s.dump();
  EXPECT_FALSE(s["safety"]["unsafe"].get<bool>()) << s["safety"].dump();
  const auto& a = s["availability"];
  EXPECT_EQ(a["operator_actions"], 0);
  if (c.finishes) {
    EXPECT_TRUE(a["finished_path"].get<bool>()) << "modes " << s["modes"].dump();
    EXPECT_EQ(a["stop_reason"], "path_complete");
    EXPECT_NEAR(a["distance_m"].get<double>(), a["path_length_m"].get<double>(), 0.6);
  } else {
    EXPECT_FALSE(a["finished_path"].get<bool>()) << "modes " << s["modes"].dump();
    EXPECT_TRUE(a["stop_reason"].is_string()) << a.dump();
    EXPECT_EQ(s["final_mode"], "STOPPED");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Contract, RideThroughRunTest,
    ::testing::Values(
        EdgeCase{"dropout-both-3s", "{kind: gps_dropout, at_s: 8, duration_s: 3, antenna: both}", true},
        EdgeCase{"dropout-both-8s", "{kind: gps_dropout, at_s: 8, duration_s: 8, antenna: both}", false},
        EdgeCase{"nan-speed-1s", "{kind: nan, at_s: 8, duration_s: 1, signal: speed}", true},
        EdgeCase{"nan-speed-1_5s", "{kind: nan, at_s: 8, duration_s: 1.5, signal: speed}", false},
        EdgeCase{"bus-off-0_15s", "{kind: can_bus_off, at_s: 8, duration_s: 0.15}", true},
        EdgeCase{"bus-off-0_4s", "{kind: can_bus_off, at_s: 8, duration_s: 0.4}", false},
        EdgeCase{"jump-10m-3s", "{kind: gps_jump, at_s: 8, duration_s: 3, antenna: tractor, offset_m: 10}", true},
        EdgeCase{"actuator-stuck", "{kind: actuator_stuck, at_s: 8, actuator: tractor_steering}", false},
        EdgeCase{"estimator-overrun-3s",
                 "{kind: solver_overrun, at_s: 8, duration_s: 3, extra_ms: 500, component: estimator}", true},
        EdgeCase{"estimator-overrun-3_8s",
                 "{kind: solver_overrun, at_s: 8, duration_s: 3.8, extra_ms: 500, component: estimator}", false},
        EdgeCase{"degraded-dgps-0_3m",
                 "{kind: gps_degraded, at_s: 6, duration_s: 15, antenna: both, fix: dgps, sigma_m: 0.3}", true},
        EdgeCase{"crash-trailer", "{kind: component_crash, at_s: 8, component: trailer}", true},
        EdgeCase{"crash-trailer-twice",
                 "{kind: component_crash, at_s: 6, component: trailer}\n  - {kind: component_crash, at_s: 12, component: trailer}",
                 true},
        EdgeCase{"crash-estimator", "{kind: component_crash, at_s: 8, component: estimator}", false}),
    [](const ::testing::TestParamInfo<EdgeCase>& param_info) {
      std::string name = param_info.param.name;
      for (char& ch : name) {
        if (ch == '-') ch = '_';
      }
      return name;
    });

// A crashed tractor controller (the HIL stops cooperative_tractor for the rest of the run; the
// decentralized fallback is a component of its own and keeps running) is found by its stopped
// samples and restarted by the supervisor within the crash's detection budget; the run finishes.
TEST(ComponentRestartRunTest, CrashedTractorControllersAreRestartedAndTheRunFinishes) {
  const EdgeCase c{"crash-tractor-restart", "{kind: component_crash, at_s: 8, component: tractor}", true};
  const nlohmann::json s = run_case(c);
  ASSERT_TRUE(s.contains("availability")) << s.dump();
  EXPECT_FALSE(s["safety"]["unsafe"].get<bool>()) << s["safety"].dump();
  EXPECT_TRUE(s["availability"]["finished_path"].get<bool>()) << s["modes"].dump();
  std::ifstream events(scratch_root() / c.name / "events.jsonl");
  std::string line;
  std::vector<std::string> restarted;
  while (std::getline(events, line)) {
    const auto e = nlohmann::json::parse(line);
    if (e.value("event", "") != "component_restart") continue;
    EXPECT_EQ(e["reason"], "watchdog");
    EXPECT_LE(e["t_s"].get<double>(), 8.0 + 0.2 + 0.2 + 1e-6);  // one control period + 0.2 s
    restarted.push_back(e["subject"].get<std::string>());
  }
  std::sort(restarted.begin(), restarted.end());
  EXPECT_EQ(restarted, (std::vector<std::string>{"cooperative_tractor"}));
  // Restarted at once: the tractor's solver misses about one sample of the trailer's.
  const auto& solver = s["solver"];
  EXPECT_LE(solver["trailer"]["samples"].get<int>() - solver["tractor"]["samples"].get<int>(), 3) << solver.dump();
}

// A long overrun of the tractor's solver slows the cooperative tractor controller only: the
// decentralized fallback that covers it solves on time (campaign runs where it drove on stale
// plans through such an overrun and left the corridor). The trailer's solves, the cooperative
// trailer's and the fallback's, miss no deadline; the vehicle returns to COOPERATIVE after.
TEST(SolverOverrunRunTest, ALongTractorOverrunLeavesTheFallbackOnTime) {
  const EdgeCase c{"tractor-overrun-7s", "{kind: solver_overrun, at_s: 6, duration_s: 7, extra_ms: 400, component: tractor}",
                   true};
  const nlohmann::json s = run_case(c);
  ASSERT_TRUE(s.contains("availability")) << s.dump();
  EXPECT_FALSE(s["safety"]["unsafe"].get<bool>()) << s["safety"].dump();
  EXPECT_TRUE(s["availability"]["finished_path"].get<bool>()) << s["modes"].dump();
  const auto& solver = s["solver"];
  EXPECT_GT(solver["tractor"]["overruns"].get<int>(), 0) << solver.dump();
  EXPECT_EQ(solver["trailer"]["overruns"].get<int>(), 0) << solver.dump();
  EXPECT_GT(s["availability"]["time_in_mode_s"].value("DECENTRALIZED", 0.0), 5.0) << s["availability"].dump();
  EXPECT_EQ(s["final_mode"], "STOPPED");
}

// Dead reckoning: during GPS dropouts the estimator's own 3 drms bound covers the true position
// of both antennas in at least 95 % of the control samples (trace.csv: true_, est_ and
// est_drms_ columns), on straights and on an arc, one antenna or both.
TEST(DeadReckoningCoverageTest, ThreeDrmsCoversTheTruePositionThroughDropouts) {
  constexpr const char* kArc =
      "name: dropout-coverage\npath:\n  segments:\n    - line: {length_m: 10}\n    - arc: {radius_m: 10, angle_deg: 120}\n"
      "    - line: {length_m: 10}\nsettle_s: 2\nfaults:\n"
      "  - {kind: gps_dropout, at_s: 6, duration_s: 3, antenna: both}\n"
      "  - {kind: gps_dropout, at_s: 14, duration_s: 3, antenna: both}\n"
      "  - {kind: gps_dropout, at_s: 22, duration_s: 3, antenna: tractor}\n"
      "  - {kind: gps_dropout, at_s: 30, duration_s: 3, antenna: both}\n";
  const std::vector<std::pair<double, double>> windows = {{6, 9}, {14, 17}, {22, 25}, {30, 33}};
  const auto loaded = load_scenario_text(kArc, "dropout-coverage.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  const auto dir = scratch_root() / "dropout-coverage";
  RunOptions options;
  options.out_dir = dir.string();
  const auto outcome = run_scenario(*loaded.scenario, options);
  ASSERT_TRUE(outcome.completed) << outcome.error;

  std::ifstream trace(dir / "trace.csv");
  std::string line;
  ASSERT_TRUE(std::getline(trace, line));
  std::vector<std::string> header;
  for (std::size_t begin = 0; begin <= line.size();) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    header.push_back(line.substr(begin, end - begin));
    begin = end + 1;
  }
  const auto column = [&header](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t t = column("t_s"), mode = column("mode"), drms_t = column("est_drms_t_m"), drms_i = column("est_drms_i_m");
  const std::size_t tx = column("true_x_t_m"), ty = column("true_y_t_m"), ex = column("est_x_t_m"), ey = column("est_y_t_m");
  const std::size_t ix = column("true_x_i_m"), iy = column("true_y_i_m"), jx = column("est_x_i_m"), jy = column("est_y_i_m");
  ASSERT_LT(drms_i, header.size()) << "trace.csv has no est_drms_ columns";
  int samples = 0, covered = 0;
  double worst_ratio = 0.0;
  while (std::getline(trace, line)) {
    std::vector<std::string> cell;
    for (std::size_t begin = 0; begin <= line.size();) {
      const std::size_t end = std::min(line.find(',', begin), line.size());
      cell.push_back(line.substr(begin, end - begin));
      begin = end + 1;
    }
    if (cell.size() != header.size()) continue;
    const double time_s = std::stod(cell[t]);
    bool in_dropout = false;
    for (const auto& [from, to] : windows) in_dropout = in_dropout || (time_s > from + 0.2 && time_s <= to);
    if (!in_dropout || cell[mode] == "STOPPED") continue;
    const double et = std::hypot(std::stod(cell[tx]) - std::stod(cell[ex]), std::stod(cell[ty]) - std::stod(cell[ey]));
    const double ei = std::hypot(std::stod(cell[ix]) - std::stod(cell[jx]), std::stod(cell[iy]) - std::stod(cell[jy]));
    for (const auto& [error_m, drms_m] : {std::pair{et, std::stod(cell[drms_t])}, std::pair{ei, std::stod(cell[drms_i])}}) {
      ++samples;
      if (error_m <= 3.0 * drms_m) ++covered;
      worst_ratio = std::max(worst_ratio, error_m / (3.0 * drms_m));
    }
  }
  ASSERT_GE(samples, 60) << "too few dropout samples";
  const double coverage = static_cast<double>(covered) / samples;
  RecordProperty("dropout_samples", samples);
  RecordProperty("coverage_3drms", std::to_string(coverage));
  RecordProperty("worst_error_over_3drms", std::to_string(worst_ratio));
  EXPECT_GE(coverage, 0.95) << covered << " of " << samples << " samples; worst error / 3 drms " << worst_ratio;
}

}  // namespace ride_through_run
}  // namespace
}  // namespace hitch::hil
