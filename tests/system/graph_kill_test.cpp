// kill -9 of the vehicle graph's process during a real-time HIL run: the standby supervisor
// (its own process, its own CAN access on the HIL's broker bus) sees the controller's
// ControlCommand stop (deadline 250 ms, lease 300 ms) within 500 ms, logs it, and stops the
// vehicle; the HIL's trace ends at rest.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/system/system_processes.hpp"

namespace hitch::system_test {
namespace {

using namespace std::chrono_literals;

// The supervisor log's first entry of that event, or null.
nlohmann::json first_event(const std::string& log, const std::string& name) {
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    const auto entry = nlohmann::json::parse(line, nullptr, false);
    if (entry.is_object() && entry.value("event", "") == name) return entry;
  }
  return nullptr;
}

TEST(GraphKillTest, KillNineOfTheGraphDuringAHilRunIsDetectedWithin500msAndEndsInStandstill) {
  const SystemRun run = make_system_run("kill");
  std::string out;
  ASSERT_EQ(run_cli({"command", "keygen", "--key", run.key_path}, out, 10), 0) << out;
  std::unique_ptr<Child> hil;
  if (const auto why = start_hil(run, hil)) {
    if (why->rfind("unsupported", 0) == 0) GTEST_SKIP() << *why;
    FAIL() << *why;
  }
  const std::int64_t hil_ready_ns = monotonic_ns();
  Child supervisor({"supervisor", "--config", run.system_yaml, "--run-for-s", "20"}, run.dir + "/supervisor.out");
  Child graph({"run", "--deployment", run.graph_yaml, "--io-base", run.hil_out, "--out", run.dir + "/run", "--dbc",
               HITCH_DBC_PATH, "--key", run.key_path},
              run.dir + "/graph.log");

  // The vehicle drives: the tractor moves at least 1 m over one second of the trace.
  const std::string trace_path = run.hil_out + "/trace.csv";
  bool driving = false;
  for (int i = 0; i < 80 && !driving; ++i) {
    std::this_thread::sleep_for(100ms);
    ASSERT_FALSE(graph.exited()) << read_file(graph.log_path());
    driving = moved_over_last(read_trace(trace_path), 1.0) > 0.7;
  }
  ASSERT_TRUE(driving) << "the trace shows no motion; graph: " << read_file(graph.log_path());
  std::string monitor;
  ASSERT_EQ(run_cli({"monitor", "--once", "--json", "--config", run.system_yaml}, monitor, 10), 0) << monitor;
  const auto snapshot = nlohmann::json::parse(monitor.substr(monitor.find('{')), nullptr, false);
  EXPECT_EQ(snapshot["supervisor"]["mode"], "COOPERATIVE") << monitor;

  const std::int64_t kill_ns = monotonic_ns();
  graph.kill_and_wait(SIGKILL);
  ASSERT_TRUE(hil->wait_exit(30)) << "the HIL did not end";
  EXPECT_EQ(hil->exit_code(), 0) << read_file(hil->log_path());
  supervisor.kill_and_wait(SIGTERM);

  const std::string log = read_file(run.dir + "/supervisor.log");
  const auto lost = first_event(log, "controller_lost");
  ASSERT_TRUE(lost.is_object()) << "no controller_lost in the supervisor's log:\n" << log;
  const double detection_ms = static_cast<double>(lost["t_mono_ns"].get<std::int64_t>() - kill_ns) * 1e-6;
  EXPECT_GT(detection_ms, 0.0);
  EXPECT_LT(detection_ms, 500.0);
  EXPECT_NE(lost.value("action", "").find("speed valve closed"), std::string::npos) << lost.dump();

  // At rest at the end: the last second of the trace moves less than 1 cm.
  const auto rows = read_trace(trace_path);
  ASSERT_GT(rows.size(), 30u);  // the trace is written at 5 Hz
  EXPECT_LT(moved_over_last(rows, 1.0), 0.01);
  // Kill to standstill on the HIL's clock (its t = 0 is within a tick of "hil ready").
  const double kill_t_s = static_cast<double>(kill_ns - hil_ready_ns) * 1e-9;
  double standstill_t_s = -1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double v = std::hypot(rows[i].x_m - rows[i - 1].x_m, rows[i].y_m - rows[i - 1].y_m) /
                     std::max(1e-6, rows[i].t_s - rows[i - 1].t_s);
    if (rows[i].t_s > kill_t_s && v < 0.01) {
      standstill_t_s = rows[i].t_s;
      break;
    }
  }
  EXPECT_GT(standstill_t_s, kill_t_s);
  // The supervisor saw its own stop end at rest: the vehicle speed it reads (WheelEncoders, the
  // one message its CAN filter lets through) below 0.05 m/s, after the stop began.
  const auto standstill = first_event(log, "standstill");
  ASSERT_TRUE(standstill.is_object()) << "no standstill in the supervisor's log:\n" << log;
  EXPECT_GT(standstill["after_stop_s"].get<double>(), 0.0);
  EXPECT_LT(std::abs(standstill["vehicle_speed_mps"].get<double>()), 0.05);
  EXPECT_GT(standstill["t_mono_ns"].get<std::int64_t>(), lost["t_mono_ns"].get<std::int64_t>());
  std::printf("kill -9 to controller_lost in the supervisor's log: %.1f ms (%s); kill to standstill: %.2f s\n",
              detection_ms, lost.value("reason", "").c_str(), standstill_t_s - kill_t_s);
  if (!HasFailure()) std::filesystem::remove_all(run.dir);  // kept for diagnosis when the test failed
}

}  // namespace
}  // namespace hitch::system_test
