// `hitch hil run` through the PXI devices: every output of the spec written, lockstep runs
// reproducible to the byte from the seed, and the two real-time modes (the vehicle loop in
// process; the HIL alone, announcing the devices an external vehicle connects to).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "hil/run/hil_run.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace pxi_run_local {  // named, not anonymous: unity builds merge this target's files

namespace fs = std::filesystem;

constexpr const char* kStraight = "path:\n  segments:\n    - line: {length_m: 30}\nsettle_s: 2\n";

fs::path scratch_root() { return fs::temp_directory_path() / ("hitch_pxi_run_" + std::to_string(::getpid())); }

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(scratch_root()); }
};
const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Scenario scenario(const std::string& name, const std::string& body) {
  const auto loaded = load_scenario_text("name: " + name + "\n" + body, name + ".yaml");
  EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front().to_string());
  return loaded.ok() ? *loaded.scenario : Scenario{};
}

nlohmann::json run(const Scenario& s, const fs::path& dir, RunOptions options) {
  fs::remove_all(dir);
  options.out_dir = dir.string();
  const auto outcome = run_scenario(s, options);
  EXPECT_TRUE(outcome.completed) << outcome.error;
  if (!outcome.completed) return {};
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

constexpr const char* kLogs[] = {"trace.csv", "can.log", "gps_tractor.nmea", "gps_trailer.nmea"};

TEST(PxiRunTest, TwoLockstepRunsWithTheSameSeedGiveIdenticalBytesAndAnotherSeedDiffers) {
  const auto s = scenario("determinism", std::string(kStraight) + "duration_s: 6\n");
  RunOptions a;
  a.seed = 3;
  run(s, scratch_root() / "seed3a", a);
  run(s, scratch_root() / "seed3b", a);
  RunOptions b;
  b.seed = 4;
  run(s, scratch_root() / "seed4", b);
  for (const char* log : kLogs) {
    const std::string first = bytes_of(scratch_root() / "seed3a" / log);
    EXPECT_GT(first.size(), 1000u) << log;
    EXPECT_EQ(first, bytes_of(scratch_root() / "seed3b" / log)) << log;
    EXPECT_NE(first, bytes_of(scratch_root() / "seed4" / log)) << log;
  }
}

TEST(PxiRunTest, WritesTheCanLogAndBothReceiversStreams) {
  const auto s = scenario("outputs", std::string(kStraight) + "duration_s: 3\n");
  const auto summary = run(s, scratch_root() / "outputs", {});
  ASSERT_TRUE(summary["completed"].get<bool>());
  const std::string can = bytes_of(scratch_root() / "outputs" / "can.log");
  // candump -L: "(seconds.micros) interface id#data"; the default start_utc is 2024-06-12 10:00:00Z.
  EXPECT_EQ(can.rfind("(1718186400.", 0), 0u) << can.substr(0, 80);
  EXPECT_NE(can.find(" 100#"), std::string::npos);  // TractorSteerCmd, sent by the vehicle loop
  EXPECT_NE(can.find(" 120#"), std::string::npos);  // HitchAngle, sent by the HIL's sensor node
  for (const char* nmea : {"gps_tractor.nmea", "gps_trailer.nmea"}) {
    const std::string text = bytes_of(scratch_root() / "outputs" / nmea);
    EXPECT_EQ(text.rfind("$GNGGA,100000.00,", 0), 0u) << nmea;
    EXPECT_NE(text.find("$GNRMC,"), std::string::npos) << nmea;
    EXPECT_NE(text.find("$GNGST,"), std::string::npos) << nmea;
  }
}

TEST(PxiRunTest, RealtimeRunPacesTheVehicleLoopToTheWallClock) {
  const auto s = scenario("realtime", std::string(kStraight) + "duration_s: 3\n");
  RunOptions options;
  options.realtime = true;
  bool ready = false;
  options.on_ready = [&](const std::string& out) { ready = fs::exists(fs::path(out) / "can.sock"); };
  const auto start = std::chrono::steady_clock::now();
  const auto summary = run(s, scratch_root() / "realtime", options);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(ready);
  EXPECT_FALSE(fs::exists(fs::symlink_status(scratch_root() / "realtime" / "can.sock")));
  ASSERT_TRUE(summary["completed"].get<bool>());
  EXPECT_GE(wall_s, 3.0);
  EXPECT_EQ(summary["modes"][0]["mode"], "COOPERATIVE");
  EXPECT_FALSE(summary["safety"]["unsafe"].get<bool>()) << summary["safety"].dump();
  EXPECT_GT(summary["tracking"]["tractor"]["all"]["samples"].get<int>(), 0);
  EXPECT_LT(summary["tracking"]["tractor"]["all"]["max_m"].get<double>(), 0.2);
}

TEST(PxiRunTest, ExternalVehicleRunAnnouncesTheSocketAndTheSerialLines) {
  const auto s = scenario("external", "path:\n  segments:\n    - line: {length_m: 30}\nsettle_s: 0.5\nduration_s: 1\n");
  RunOptions options;
  options.realtime = true;
  options.external_vehicle = true;
  bool socket = false, tractor = false, trailer = false;
  options.on_ready = [&](const std::string& out) {
    socket = fs::exists(fs::path(out) / "can.sock");
    tractor = fs::is_symlink(fs::path(out) / "gps-tractor") && fs::exists(fs::path(out) / "gps-tractor");
    trailer = fs::is_symlink(fs::path(out) / "gps-trailer") && fs::exists(fs::path(out) / "gps-trailer");
  };
  const auto summary = run(s, scratch_root() / "external", options);
  EXPECT_TRUE(socket);
  EXPECT_TRUE(tractor);
  EXPECT_TRUE(trailer);
  // Gone once the run ended: the links would point at pty slaves that no longer exist.
  for (const char* name : {"can.sock", "gps-tractor", "gps-trailer"}) {
    EXPECT_FALSE(fs::exists(fs::symlink_status(scratch_root() / "external" / name))) << name;
  }
  ASSERT_TRUE(summary["completed"].get<bool>());
  // Nobody commanded the nodes: they held and braked, the vehicle stayed where it was.
  EXPECT_EQ(summary["final_mode"], "IDLE");
  EXPECT_EQ(summary["tracking"]["tractor"]["all"]["samples"], 0);
}

constexpr const char* kBulkyLogs[] = {"trace.csv", "can.log", "gps_tractor.nmea", "gps_trailer.nmea", "path.csv",
                                      "run.mcap"};

TEST(PxiRunTest, KeepLogsFailedRemovesTheBulkyLogsOfASafeRunAfterTheyWereWritten) {
  const auto s = scenario("keep-failed-safe", std::string(kStraight) + "duration_s: 3\n");
  RunOptions options;
  options.keep_logs = KeepLogs::kFailed;
  int logs_seen = 0;
  options.on_outputs_written = [&](const std::string& out, std::string&) {
    for (const char* log : kBulkyLogs) logs_seen += fs::exists(fs::path(out) / log) ? 1 : 0;
    return true;
  };
  const fs::path dir = scratch_root() / "keep-failed-safe";
  const auto summary = run(s, dir, options);
  ASSERT_TRUE(summary["completed"].get<bool>());
  ASSERT_FALSE(summary["safety"]["unsafe"].get<bool>()) << summary["safety"].dump();
  EXPECT_EQ(logs_seen, 6);  // the plots' hook still sees every log
  for (const char* log : kBulkyLogs) EXPECT_FALSE(fs::exists(dir / log)) << log;
  EXPECT_TRUE(fs::exists(dir / "events.jsonl"));
  EXPECT_EQ(summary["logs"]["keep"], "failed");
  EXPECT_FALSE(summary["logs"]["bulky_kept"].get<bool>());
  EXPECT_EQ(summary["trace_sha256"].get<std::string>().size(), 64u);
}

TEST(PxiRunTest, KeepLogsFailedKeepsEveryLogOfAnUnsafeRunAndNoneKeepsNone) {
  // Drives off 0.5 m beside the path with a 0.2 m corridor (the supervisor's own corridor
  // widened so that it does not stop first): unsafe.
  const auto s = scenario("keep-unsafe", std::string(kStraight) +
                                             "duration_s: 3\ninitial: {lateral_offset_m: 0.5}\n"
                                             "supervisor: {corridor_m: 0.2, config: {tracking: {warning_m: 5, corridor_m: 6}}}\n");
  RunOptions failed;
  failed.keep_logs = KeepLogs::kFailed;
  const auto kept = run(s, scratch_root() / "keep-unsafe-failed", failed);
  ASSERT_TRUE(kept["safety"]["unsafe"].get<bool>()) << kept["safety"].dump();
  EXPECT_TRUE(kept["logs"]["bulky_kept"].get<bool>());
  for (const char* log : kBulkyLogs) EXPECT_TRUE(fs::exists(scratch_root() / "keep-unsafe-failed" / log)) << log;

  RunOptions none;
  none.keep_logs = KeepLogs::kNone;
  const auto removed = run(s, scratch_root() / "keep-unsafe-none", none);
  ASSERT_TRUE(removed["safety"]["unsafe"].get<bool>());
  EXPECT_EQ(removed["logs"]["keep"], "none");
  for (const char* log : kBulkyLogs) EXPECT_FALSE(fs::exists(scratch_root() / "keep-unsafe-none" / log)) << log;
  EXPECT_TRUE(fs::exists(scratch_root() / "keep-unsafe-none" / "events.jsonl"));
}

TEST(PxiRunTest, AFailingOutputHookFailsTheRunAndKeepsItsLogs) {
  const auto s = scenario("hook-fails", std::string(kStraight) + "duration_s: 3\n");
  RunOptions options;
  options.keep_logs = KeepLogs::kNone;
  options.out_dir = (scratch_root() / "hook-fails").string();
  options.on_outputs_written = [](const std::string&, std::string& error) {
    error = "plots: no matplotlib";
    return false;
  };
  const auto outcome = run_scenario(s, options);
  EXPECT_FALSE(outcome.completed);
  EXPECT_EQ(outcome.error, "plots: no matplotlib");
  EXPECT_TRUE(fs::exists(scratch_root() / "hook-fails" / "can.log"));
}

TEST(PxiRunTest, AnExternalVehicleNeedsTheWallClock) {
  const auto s = scenario("external-lockstep", std::string(kStraight) + "duration_s: 3\n");
  RunOptions options;
  options.out_dir = (scratch_root() / "external-lockstep").string();
  options.external_vehicle = true;
  const auto outcome = run_scenario(s, options);
  EXPECT_FALSE(outcome.completed);
  EXPECT_NE(outcome.error.find("--realtime"), std::string::npos) << outcome.error;
}

}  // namespace pxi_run_local
}  // namespace hitch::hil
