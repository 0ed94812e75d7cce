// The availability contract (hil-interface.md, "Availability") in the HIL, one fault kind at a
// time: at the edge of its ride-through range the run finishes the path without an operator
// (summary.json availability.finished_path), just past it the run stops safely.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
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
  const char* stop_reason = nullptr;  // past it: the reason the stop must give (null: any)
};

// Runs a loaded scenario in scratch_root() / dir_name and returns its summary.json; null, with
// the failure recorded, when the scenario did not load or the run did not complete.
nlohmann::json run_loaded(const ScenarioLoad& loaded, const std::string& dir_name) {
  EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? dir_name : loaded.errors.front().to_string());
  if (!loaded.ok()) return {};
  const auto dir = scratch_root() / dir_name;
  RunOptions options;
  options.out_dir = dir.string();
  const auto outcome = run_scenario(*loaded.scenario, options);
  EXPECT_TRUE(outcome.completed) << outcome.error;
  if (!outcome.completed) return {};
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

nlohmann::json run_case(const EdgeCase& c) {
  const std::string text = std::string("name: ") + c.name + "\n" + kLine + "faults:\n  - " + c.fault + "\n";
  return run_loaded(load_scenario_text(text, std::string(c.name) + ".yaml"), c.name);
}

// trace.csv's header and rows, split at commas (rows with another number of cells are left out).
struct Trace {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const char* name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  for (std::size_t begin = 0; begin <= line.size();) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    cells.push_back(line.substr(begin, end - begin));
    begin = end + 1;
  }
  return cells;
}

Trace read_trace(const std::filesystem::path& path) {
  Trace trace;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return trace;
  trace.header = split_cells(line);
  while (std::getline(in, line)) {
    auto cells = split_cells(line);
    if (cells.size() == trace.header.size()) trace.rows.push_back(std::move(cells));
  }
  return trace;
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
    if (c.stop_reason != nullptr) {
      EXPECT_EQ(a["stop_reason"], c.stop_reason) << a.dump();
    }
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
        // Just past the range: 9 restarts (restart-ms 20 + the 2.816 ms wait each), back on the
        // bus after 0.205 s, beyond the 0.18 s the supervisor waits.
        EdgeCase{"bus-off-0_2s", "{kind: can_bus_off, at_s: 8, duration_s: 0.2}", false, "can_bus_off"},
        // Three at the edge within a second (21 restarts, past the driver's 16 per second): the
        // supervisor counts a held fault's active time across onsets, so this stops safely by
        // the 0.18 s outage at the latest, by the spent budget otherwise.
        EdgeCase{"bus-off-three-within-1s",
                 "{kind: can_bus_off, at_s: 8, duration_s: 0.15}\n  - {kind: can_bus_off, at_s: 8.4, duration_s: 0.15}"
                 "\n  - {kind: can_bus_off, at_s: 8.8, duration_s: 0.15}",
                 false, "can_bus_off"},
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
  ASSERT_FALSE(run_loaded(load_scenario_text(kArc, "dropout-coverage.yaml"), "dropout-coverage").is_null());

  const Trace trace = read_trace(scratch_root() / "dropout-coverage" / "trace.csv");
  const std::size_t t = trace.column("t_s"), mode = trace.column("mode"), drms_t = trace.column("est_drms_t_m"),
                    drms_i = trace.column("est_drms_i_m");
  const std::size_t tx = trace.column("true_x_t_m"), ty = trace.column("true_y_t_m"), ex = trace.column("est_x_t_m"),
                    ey = trace.column("est_y_t_m");
  const std::size_t ix = trace.column("true_x_i_m"), iy = trace.column("true_y_i_m"), jx = trace.column("est_x_i_m"),
                    jy = trace.column("est_y_i_m");
  ASSERT_LT(drms_i, trace.header.size()) << "trace.csv has no est_drms_ columns";
  int samples = 0, covered = 0;
  double worst_ratio = 0.0;
  for (const auto& cell : trace.rows) {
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

// A hitch-angle reading stuck for 15 s through the paper path's first arc (ride-through
// campaign run 14): once the supervisor has found it stuck, the estimator takes beta from its
// own two yaws instead of holding the frozen reading as eq. (1)'s exogenous beta. Holding it
// pulled the trailer's slip eta to its 0.25 bound and the tractor's yaw 6.9 deg off while the
// trailer swung out; when the reading came back the fallback's correction jackknifed the
// vehicle. Taken from the estimate, eta stays near the truth (0.9), the yaw within a few
// degrees, and the run finishes the path.
TEST(StuckHitchSensorRunTest, ALongStuckReadingIsTakenFromTheEstimateAndTheRunFinishes) {
  constexpr const char* kRun14 =
      "name: stuck-hitch-15s\nseed: 3810379200311094814\nspeed_mps: 1.0\nsettle_s: 5\npath: {preset: paper}\n"
      "controller: cooperative\nreference: preview\n"
      "plant:\n  mu: 0.9\n  kappa: 0.85\n  eta: 0.9\n  gps_sigma_m: 0.02\n"
      "  slip_patches:\n    - {from_m: 40, to_m: 60, mu: 0.8, kappa: 0.75, eta: 0.8}\n"
      "supervisor:\n  corridor_m: 1.0\n"
      "faults:\n  - {kind: sensor_stuck, at_s: 29.547, duration_s: 14.964, sensor: hitch_angle}\n";
  const nlohmann::json s = run_loaded(load_scenario_text(kRun14, "stuck-hitch-15s.yaml"), "stuck-hitch-15s");
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["safety"]["unsafe"].get<bool>()) << s["safety"].dump();
  const auto& f = s["faults"][0];
  ASSERT_FALSE(f["detected_at_s"].is_null()) << f.dump();
  EXPECT_EQ(f["response"], "DECENTRALIZED") << f.dump();
  EXPECT_TRUE(s["availability"]["finished_path"].get<bool>()) << s["availability"].dump() << s["modes"].dump();

  const Trace trace = read_trace(scratch_root() / "stuck-hitch-15s" / "trace.csv");
  const std::size_t t = trace.column("t_s"), eta = trace.column("est_eta"), yaw = trace.column("est_theta_rad"),
                    true_yaw = trace.column("true_theta_rad");
  ASSERT_LT(true_yaw, trace.header.size()) << "trace.csv has no est_eta / yaw columns";
  const double detected_s = f["detected_at_s"].get<double>();
  double lowest_eta = 1.0, worst_yaw_deg = 0.0;
  int samples = 0;
  for (const auto& cell : trace.rows) {
    const double time_s = std::stod(cell[t]);
    if (time_s < detected_s || time_s > 29.547 + 14.964) continue;
    ++samples;
    lowest_eta = std::min(lowest_eta, std::stod(cell[eta]));
    const double yaw_error = std::remainder(std::stod(cell[yaw]) - std::stod(cell[true_yaw]), 2.0 * std::numbers::pi);
    worst_yaw_deg = std::max(worst_yaw_deg, std::abs(yaw_error) * 180.0 / std::numbers::pi);
  }
  ASSERT_GE(samples, 50) << "too few samples while the reading was stuck";
  RecordProperty("lowest_eta_while_stuck", std::to_string(lowest_eta));
  RecordProperty("worst_tractor_yaw_error_deg", std::to_string(worst_yaw_deg));
  EXPECT_GT(lowest_eta, 0.7) << "eta pulled towards its bound: the frozen beta is still in the model";
  EXPECT_LT(worst_yaw_deg, 3.5);
}

// A hitch reading frozen while the trailer steering holds the trailer on a straight with a few
// degrees of delta_i (tests/hil_run/data/stuck-hitch-steered-straight.yaml): the estimator's
// slip eta follows the frozen reading down, so only the reading against theta - psi + delta_i
// shows the departure. Detected within the spec's 3 s of the true angle leaving the frozen
// value by 2 deg, with a second to spare, and the run finishes the path.
TEST(StuckHitchSensorRunTest, AReadingFrozenWhileTheTrailerIsSteeredOnAStraightIsFoundWithinItsBudget) {
  const char* source = std::getenv("HITCH_SOURCE_DIR");
  const std::filesystem::path file =
      std::filesystem::path(source ? source : ".") / "tests/hil_run/data/stuck-hitch-steered-straight.yaml";
  const nlohmann::json s = run_loaded(load_scenario_file(file.string()), "stuck-hitch-steered-straight");
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["safety"]["unsafe"].get<bool>()) << s["safety"].dump();
  const auto& f = s["faults"][0];
  ASSERT_TRUE(f["detection_required"].get<bool>()) << f.dump();
  ASSERT_FALSE(f["detected_at_s"].is_null()) << f.dump();
  EXPECT_EQ(f["detected_by"], "stuck_sensor_monitor") << f.dump();
  const double budget_from_s = f["budget_from_s"].get<double>();
  const double detected_s = f["detected_at_s"].get<double>();
  EXPECT_NEAR(budget_from_s, 23.76, 0.5) << "the truth left the frozen value elsewhere: the case has changed";
  RecordProperty("detection_after_departure_s", std::to_string(detected_s - budget_from_s));
  EXPECT_LE(detected_s - budget_from_s, f["budget_s"].get<double>() - 1.0) << f.dump();
  EXPECT_TRUE(s["availability"]["finished_path"].get<bool>()) << s["availability"].dump();
}

}  // namespace ride_through_run
}  // namespace
}  // namespace hitch::hil
