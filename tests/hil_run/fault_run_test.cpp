// Each fault kind of the spec injected into a short run (a straight line, or a line, an arc and
// a line where the fault needs the signal to move), judged as summary.json reports it: detected
// within its budget, by which monitor, the mode it led to, and the run not unsafe.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "hil/run/hil_run.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace {

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir ? dir : ".";
}

constexpr const char* kStraight = "path:\n  segments:\n    - line: {length_m: 30}\nsettle_s: 2\n";
// The arc starts 7.6 m (7.6 s) after the start: the hitch angle and the steering move there.
constexpr const char* kCurve =
    "path:\n  segments:\n    - line: {length_m: 10}\n    - arc: {radius_m: 10, angle_deg: 90}\n"
    "    - line: {length_m: 10}\nsettle_s: 2\n";

std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / ("hitch_fault_run_" + std::to_string(::getpid()));
}

// The runs' folders go when the test program ends.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(scratch_root()); }
};
const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

struct Run {
  nlohmann::json summary;
  std::filesystem::path dir;
};

Run run_yaml(const std::string& name, const std::string& body, std::optional<std::uint64_t> seed = std::nullopt) {
  Run run;
  const auto loaded = load_scenario_text("name: " + name + "\n" + body, name + ".yaml");
  EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front().to_string());
  if (!loaded.ok()) return run;
  run.dir = scratch_root() / name;
  std::filesystem::remove_all(run.dir);
  RunOptions options;
  options.out_dir = run.dir.string();
  options.seed = seed;
  const auto outcome = run_scenario(*loaded.scenario, options);
  EXPECT_TRUE(outcome.completed) << outcome.error;
  if (!outcome.completed) return run;
  std::ifstream in(run.dir / "summary.json");
  run.summary = nlohmann::json::parse(in);
  return run;
}

// The one fault of a run, and that the run was safe (with the reasons when it was not).
const nlohmann::json& only_fault(const Run& run) {
  static const nlohmann::json empty = nlohmann::json::object();
  EXPECT_FALSE(run.summary["safety"]["unsafe"].get<bool>()) << run.summary["safety"].dump();
  if (run.summary["faults"].size() != 1u) {
    ADD_FAILURE() << "faults: " << run.summary["faults"].dump();
    return empty;
  }
  return run.summary["faults"][0];
}

std::string read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string text;
  for (std::string line; std::getline(in, line);) text += line + '\n';
  return text;
}

double latency_s(const nlohmann::json& fault) {
  return fault["detected_at_s"].is_number() ? fault["detected_at_s"].get<double>() - fault["at_s"].get<double>() : 1e9;
}

TEST(FaultRunTest, TractorGpsDropoutIsDetectedWithinHalfASecondAndDecentralizes) {
  const auto run = run_yaml("gps-dropout", std::string(kStraight) + "duration_s: 9\nfaults:\n"
                                            "  - {kind: gps_dropout, at_s: 4, duration_s: 1, antenna: tractor}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.5);
  EXPECT_EQ(f["detected_by"], "gps_monitor");
  EXPECT_EQ(f["response"], "DECENTRALIZED");
}

TEST(FaultRunTest, DropoutUnderTwoTenthsOfASecondNeedNotBeDetected) {
  const auto run = run_yaml("gps-blip", std::string(kStraight) + "duration_s: 7\nfaults:\n"
                                         "  - {kind: gps_dropout, at_s: 4, duration_s: 0.1, antenna: both}\n");
  const auto& f = only_fault(run);
  EXPECT_FALSE(f["detection_required"].get<bool>());
  EXPECT_FALSE(f["missed"].get<bool>());
}

TEST(FaultRunTest, DegradedFixIsReportedByTheGpsMonitor) {
  const auto run = run_yaml("gps-degraded", std::string(kStraight) + "duration_s: 9\nfaults:\n"
                                             "  - {kind: gps_degraded, at_s: 4, duration_s: 2, antenna: both, fix: rtk_float}\n");
  const auto& f = only_fault(run);
  EXPECT_EQ(f["detected_by"], "gps_monitor");
  EXPECT_LE(latency_s(f), 0.5);
  EXPECT_EQ(f["response"], "DECENTRALIZED");
}

TEST(FaultRunTest, GpsJumpIsDetectedWithinHalfASecond) {
  const auto run = run_yaml("gps-jump", std::string(kStraight) + "duration_s: 9\nfaults:\n"
                                         "  - {kind: gps_jump, at_s: 4, duration_s: 1, antenna: tractor, offset_m: 5}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.5);
  EXPECT_EQ(f["detected_by"], "gps_monitor");
}

TEST(FaultRunTest, SolverOverrunPastTheDeadlineIsDetectedWithinThreeSamples) {
  const auto run = run_yaml("overrun", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                        "  - {kind: solver_overrun, at_s: 4, duration_s: 3, component: tractor, extra_ms: 300}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.6 + 1e-9);
  EXPECT_EQ(f["detected_by"], "solver_monitor");
  EXPECT_EQ(f["response"], "DECENTRALIZED");
  EXPECT_GE(run.summary["solver"]["tractor"]["overruns"].get<int>(), 3);
}

// A late estimator is alive: its releases that the runtime reports late or busy keep its
// heartbeat, so the solver monitor judges them as overruns before the watchdog could call
// the silence a crash (a 90 ms solve, past its 25 ms deadline, for four 50 ms samples).
TEST(FaultRunTest, EstimatorOverrunIsJudgedAsAnOverrunNotAsACrash) {
  const auto run = run_yaml("overrun-estimator", std::string(kStraight) + "duration_s: 8\nfaults:\n"
                                                  "  - {kind: solver_overrun, at_s: 4, duration_s: 0.22, component: estimator, extra_ms: 90}\n");
  const auto& f = only_fault(run);
  EXPECT_TRUE(f["detection_required"].get<bool>());
  EXPECT_EQ(f["detected_by"], "solver_monitor");
  EXPECT_FALSE(f["missed"].get<bool>());
}

TEST(FaultRunTest, OverrunThatStillMeetsTheDeadlineChangesNothing) {
  const auto run = run_yaml("overrun-ok", std::string(kStraight) + "duration_s: 8\nfaults:\n"
                                           "  - {kind: solver_overrun, at_s: 4, duration_s: 3, component: tractor, extra_ms: 50}\n");
  const auto& f = only_fault(run);
  EXPECT_TRUE(f["detected_at_s"].is_null());
  EXPECT_FALSE(f["detection_required"].get<bool>());
  EXPECT_EQ(run.summary["solver"]["tractor"]["overruns"], 0);
  EXPECT_EQ(run.summary["modes"].size(), 1u) << run.summary["modes"].dump();
}

TEST(FaultRunTest, LossOfEveryCanMessageIsDetectedWithinHalfASecondAndStops) {
  const auto run = run_yaml("can-loss", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                         "  - {kind: can_loss, at_s: 4, duration_s: 1, message: all, rate: 1.0}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.5);
  EXPECT_EQ(f["detected_by"], "can_monitor");
  EXPECT_EQ(f["response"], "SAFE_STOP");
}

TEST(FaultRunTest, CorruptCanFramesAreReported) {
  const auto run = run_yaml("can-corrupt", std::string(kStraight) + "duration_s: 8\nfaults:\n"
                                            "  - {kind: can_corrupt, at_s: 4, duration_s: 2, message: all, rate: 0.5}\n");
  const auto& f = only_fault(run);
  EXPECT_FALSE(f["detected_at_s"].is_null());
  EXPECT_LE(latency_s(f), 2.0);
}

TEST(FaultRunTest, BusOffIsDetectedWithinTwoTenthsOfASecondAndStopsPastItsRideThrough) {
  const auto run = run_yaml("bus-off", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                        "  - {kind: can_bus_off, at_s: 4, duration_s: 0.5}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.2);
  EXPECT_EQ(f["detected_by"], "can_monitor");
  EXPECT_EQ(f["response"], "DECENTRALIZED") << "first degraded, then stopped past 0.18 s";
  EXPECT_EQ(run.summary["final_mode"], "STOPPED");
  EXPECT_EQ(run.summary["availability"]["stop_reason"], "can_bus_off");
}

TEST(FaultRunTest, StuckHitchAngleIsDetectedWithinThreeSecondsOfTheCurveAndRiddenThrough) {
  const auto run = run_yaml("stuck-hitch", std::string(kCurve) + "duration_s: 16\nfaults:\n"
                                            "  - {kind: sensor_stuck, at_s: 4, sensor: hitch_angle}\n");
  const auto& f = only_fault(run);
  ASSERT_TRUE(f["detection_required"].get<bool>()) << f.dump();
  ASSERT_FALSE(f["detected_at_s"].is_null()) << f.dump();
  EXPECT_LE(f["detected_at_s"].get<double>(), f["budget_from_s"].get<double>() + 3.0);
  EXPECT_EQ(f["detected_by"], "stuck_sensor_monitor");
  EXPECT_EQ(f["response"], "DECENTRALIZED") << "observable from the two antennas: taken from the estimate";
  EXPECT_TRUE(run.summary["safety"]["stop_requested_at_s"].is_null()) << run.summary["modes"].dump();
}

// A steering sensor stuck in the loop makes its PI loop drive the actuator away (it matters);
// the speed at a constant setpoint does not move.
// Session 3's false alarm: no fault, 0.8 m/s, the first 100 s of the paper path. Leaving the
// first arc the trailer steers to -6 deg; the hitch sensor at RJ1 reads theta - psi + eta
// delta_i, so judged against theta - psi alone (paper_model) the residual passes 4 deg for 1 s
// at 92.1 s and the run safe-stops. Against the drawbar's reading (the default) it is clean.
constexpr const char* kFirstArcAt0_8Mps =
    "seed: 1\nspeed_mps: 0.8\nsettle_s: 5\nduration_s: 100\npath: {preset: paper}\n"
    "plant:\n  mu: 0.9\n  kappa: 0.85\n  eta: 0.9\n  gps_sigma_m: 0.02\n"
    "  slip_patches:\n    - {from_m: 40, to_m: 60, mu: 0.8, kappa: 0.75, eta: 0.8}\n";

TEST(FaultRunTest, NoFaultAt0_8MpsRaisesNoStuckHitchSensorLeavingTheFirstArc) {
  const auto run = run_yaml("no-fault-0.8", kFirstArcAt0_8Mps);
  EXPECT_FALSE(run.summary["safety"]["unsafe"].get<bool>()) << run.summary["safety"].dump();
  ASSERT_EQ(run.summary["modes"].size(), 1u) << run.summary["modes"].dump();
  EXPECT_EQ(run.summary["final_mode"], "COOPERATIVE");
  EXPECT_EQ(read_lines(run.dir / "events.jsonl").find("sensor_stuck"), std::string::npos);
}

TEST(FaultRunTest, StuckSensorWhoseSignalNeverMovesNeedNotBeDetected) {
  const auto run = run_yaml("stuck-straight", std::string(kStraight) + "duration_s: 8\nfaults:\n"
                                               "  - {kind: sensor_stuck, at_s: 4, sensor: speed}\n");
  const auto& f = only_fault(run);
  EXPECT_FALSE(f["detection_required"].get<bool>()) << f.dump();
}

TEST(FaultRunTest, NoisySpeedSensorDoesNotMakeTheRunUnsafe) {
  const auto run = run_yaml("speed-noise", std::string(kStraight) + "duration_s: 9\nfaults:\n"
                                            "  - {kind: sensor_noise, at_s: 4, duration_s: 3, sensor: speed, sigma: 0.5}\n");
  const auto& f = only_fault(run);
  EXPECT_FALSE(f["detection_required"].get<bool>());
  EXPECT_EQ(f["kind"], "sensor_noise");
}

TEST(FaultRunTest, NanSpeedForOneSecondIsDetectedWithinOneControlSampleAndRiddenThrough) {
  const auto run = run_yaml("nan-speed", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                          "  - {kind: nan, at_s: 4, duration_s: 1, signal: speed}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.2);
  EXPECT_EQ(f["detected_by"], "input_monitor");
  EXPECT_EQ(f["response"], "DECENTRALIZED");
  EXPECT_TRUE(run.summary["safety"]["stop_requested_at_s"].is_null()) << run.summary["modes"].dump();
  EXPECT_EQ(run.summary["final_mode"], "COOPERATIVE") << "back in the nominal mode 1 s after the burst";
}

TEST(FaultRunTest, PermanentNanSpeedStillStopsThePlantInTime) {
  const auto run = run_yaml("nan-speed-forever", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                                  "  - {kind: nan, at_s: 4, signal: speed}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.2);
  const auto& safety = run.summary["safety"];
  ASSERT_TRUE(safety["standstill_at_s"].is_number()) << safety.dump();
  EXPECT_LE(safety["standstill_at_s"].get<double>() - safety["stop_requested_at_s"].get<double>(), 1.0 / 0.5 + 2.0);
}

// The trailer's steering ECU reports its own fault (ActuatorState 4, NodeState 3): the stop
// comes before the command has moved away from the stuck position, within 0.2 s of the fault.
TEST(FaultRunTest, StuckTrailerSteeringIsReportedByItsEcuAndStopsBeforeTheCommandMoves) {
  const auto run = run_yaml("stuck-actuator", std::string(kCurve) + "duration_s: 16\nfaults:\n"
                                               "  - {kind: actuator_stuck, at_s: 4, actuator: trailer_steering}\n");
  const auto& f = only_fault(run);
  ASSERT_FALSE(f["detected_at_s"].is_null()) << f.dump();
  EXPECT_LE(latency_s(f), 0.2);
  EXPECT_EQ(f["detected_by"], "actuator_monitor");
  EXPECT_EQ(f["response"], "SAFE_STOP");
  EXPECT_FALSE(f["missed"].get<bool>());
}

TEST(FaultRunTest, EstimatorCrashIsDetectedWithinItsPeriodPlusTwoTenths) {
  const auto run = run_yaml("crash-estimator", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                                "  - {kind: component_crash, at_s: 4, component: estimator}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.05 + 0.2);
  EXPECT_EQ(f["detected_by"], "health_monitor");
  EXPECT_EQ(f["response"], "SAFE_STOP");
}

TEST(FaultRunTest, TractorControllerCrashIsDetectedWithinItsPeriodPlusTwoTenths) {
  const auto run = run_yaml("crash-tractor", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                              "  - {kind: component_crash, at_s: 4, component: tractor}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.2 + 0.2);
  EXPECT_EQ(f["detected_by"], "health_monitor");
  // Ridden through: the fallback set while the crashed controllers are restarted.
  EXPECT_EQ(f["response"], "DECENTRALIZED");
  EXPECT_EQ(run.summary["final_mode"], "COOPERATIVE");
}

TEST(FaultRunTest, LowlevelCrashIsDetectedWithinItsPeriodPlusTwoTenths) {
  const auto run = run_yaml("crash-lowlevel", std::string(kStraight) + "duration_s: 10\nfaults:\n"
                                               "  - {kind: component_crash, at_s: 4, component: lowlevel}\n");
  const auto& f = only_fault(run);
  EXPECT_LE(latency_s(f), 0.01 + 0.2);
  EXPECT_EQ(f["detected_by"], "health_monitor");
}

// A fault that the run never reaches is listed, not judged.
TEST(FaultRunTest, FaultAfterTheRunsEndIsListedAsNotInjected) {
  const auto run = run_yaml("late-fault", std::string(kStraight) + "duration_s: 5\nfaults:\n"
                                           "  - {kind: can_bus_off, at_s: 60}\n");
  const auto& f = only_fault(run);
  EXPECT_FALSE(f["injected"].get<bool>());
  EXPECT_TRUE(f["detected_at_s"].is_null());
}

constexpr const char* kSeveralFaults =
    "duration_s: 12\nfaults:\n"
    "  - {kind: gps_degraded, at_s: 3, duration_s: 2, antenna: trailer, fix: dgps}\n"
    "  - {kind: sensor_noise, at_s: 3, duration_s: 4, sensor: speed, sigma: 0.3}\n"
    "  - {kind: can_corrupt, at_s: 5, duration_s: 2, message: HitchAngle, rate: 0.3}\n"
    "  - {kind: solver_overrun, at_s: 6, duration_s: 2, component: trailer, extra_ms: 400}\n";

TEST(FaultRunDeterminismTest, SeveralFaultsGiveTheSameTraceTwiceAndAnotherSeedAnother) {
  const auto a = run_yaml("several-a", std::string(kStraight) + kSeveralFaults);
  const auto b = run_yaml("several-b", std::string(kStraight) + kSeveralFaults);
  const auto c = run_yaml("several-c", std::string(kStraight) + kSeveralFaults, 2);
  ASSERT_TRUE(a.summary.contains("trace_sha256"));
  EXPECT_EQ(a.summary["trace_sha256"], b.summary["trace_sha256"]);
  EXPECT_EQ(a.summary["faults"], b.summary["faults"]);
  EXPECT_EQ(a.summary["modes"], b.summary["modes"]);
  EXPECT_NE(a.summary["trace_sha256"], c.summary["trace_sha256"]);
  // events.jsonl is as reproducible as the trace.
  const std::string events_a = read_lines(a.dir / "events.jsonl");
  const std::string events_b = read_lines(b.dir / "events.jsonl");
  EXPECT_FALSE(events_a.empty());
  EXPECT_EQ(events_a, events_b);
}

TEST(FaultRunOutputTest, SummaryWithFaultsValidatesAndEventsListInjectionsAndDetections) {
  const auto run = run_yaml("outputs", std::string(kStraight) + "duration_s: 9\nfaults:\n"
                                        "  - {kind: gps_dropout, at_s: 4, duration_s: 1, antenna: tractor}\n");
  const std::string command = "/usr/bin/python3 " + source_dir() + "/tests/hil_run/validate_json.py " + source_dir() +
                              "/schemas/summary.schema.json " + (run.dir / "summary.json").string();
  EXPECT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(run.dir / "events.jsonl");
  int starts = 0, ends = 0, detections = 0, modes = 0;
  double last_t_s = -1.0;
  for (std::string line; std::getline(in, line);) {
    const auto e = nlohmann::json::parse(line);
    EXPECT_GE(e["t_s"].get<double>(), last_t_s) << line;
    last_t_s = e["t_s"].get<double>();
    if (e["event"] == "fault_start") ++starts;
    if (e["event"] == "fault_end") ++ends;
    if (e["event"] == "detection") ++detections;
    if (e["event"] == "mode") ++modes;
  }
  EXPECT_EQ(starts, 1);
  EXPECT_EQ(ends, 1);
  EXPECT_EQ(detections, 1);
  EXPECT_EQ(modes, static_cast<int>(run.summary["modes"].size()));
}

}  // namespace
}  // namespace hitch::hil
