// The vehicle with DDS Security on, as real processes on loopback: the HIL, the vehicle
// graph (identity graph), the standby supervisor (standby), hitch monitor (monitor) and
// hitch command (operator-NAME), each with its identity from `hitch security init`.
//
// The spoofing attack: while the graph drives, a participant without a certificate of this
// vehicle writes ControlCommand at 50 Hz and one with the monitor's identity tries to; the
// graph is killed with SIGKILL; the standby must still see the controller stop and stop the
// vehicle within 500 ms. Operators: a granted one is accepted (by the graph before the kill,
// by the standby after it) and named by subject, one signing with another key is refused by
// the graph and named by subject, a revoked one is refused at the handshake and named by subject in the standby's log.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/system/system_processes.hpp"

namespace hitch::system_test {
namespace {

using namespace std::chrono_literals;

nlohmann::json first_event(const std::string& log, const std::string& name) {
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    const auto entry = nlohmann::json::parse(line, nullptr, false);
    if (entry.is_object() && entry.value("event", "") == name) return entry;
  }
  return nullptr;
}

// The line of `said` (hitch command's verdicts, "source: text") from `source`; empty if none.
std::string verdict_from(const std::string& said, const std::string& source) {
  std::istringstream lines(said);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(source + ": ", 0) == 0) return line;
  }
  return {};
}

TEST(SecureGraphTest, SpooferCannotHideTheGraphsKillAndOperatorsAreNamedByTheirCertificates) {
  const SystemRun run = make_system_run("secure");
  const std::string security = run.dir + "/security";
  std::string out;
  ASSERT_EQ(run_cli({"security", "init", security, "--vehicle", "tractor-7", "--partition", run.partition}, out, 60), 0) << out;
  ASSERT_EQ(run_cli({"security", "add-operator", "alice", "--dir", security}, out, 30), 0) << out;
  ASSERT_EQ(run_cli({"security", "add-operator", "carol", "--dir", security}, out, 30), 0) << out;
  std::filesystem::create_directories(run.dir + "/carol-laptop");
  std::filesystem::copy(security + "/operator-carol", run.dir + "/carol-laptop/operator-carol");  // what carol keeps
  ASSERT_EQ(run_cli({"security", "revoke", "carol", "--dir", security}, out, 30), 0) << out;
  ASSERT_EQ(run_cli({"command", "keygen", "--key", run.key_path}, out, 10), 0) << out;
  ASSERT_EQ(run_cli({"command", "keygen", "--key", run.wrong_key_path}, out, 10), 0) << out;
  // Every hitch process started from here on takes its role's identity under `security`.
  ::setenv("HITCH_DDS_SECURITY_DIR", security.c_str(), 1);

  std::unique_ptr<Child> hil;
  if (const auto why = start_hil(run, hil)) {
    if (why->rfind("unsupported", 0) == 0) GTEST_SKIP() << *why;
    FAIL() << *why;
  }
  Child supervisor({"supervisor", "--config", run.system_yaml, "--run-for-s", "40"}, run.dir + "/supervisor.out");
  Child graph({"run", "--deployment", run.graph_yaml, "--io-base", run.hil_out, "--out", run.dir + "/run", "--dbc",
               HITCH_DBC_PATH, "--key", run.key_path},
              run.dir + "/graph.log");
  const std::string trace_path = run.hil_out + "/trace.csv";
  bool driving = false;
  for (int i = 0; i < 100 && !driving; ++i) {
    std::this_thread::sleep_for(100ms);
    ASSERT_FALSE(graph.exited()) << read_file(graph.log_path());
    driving = moved_over_last(read_trace(trace_path), 1.0) > 0.7;
  }
  ASSERT_TRUE(driving) << "the trace shows no motion; graph: " << read_file(graph.log_path());
  std::string monitor;
  ASSERT_EQ(run_cli({"monitor", "--once", "--json", "--config", run.system_yaml}, monitor, 15), 0) << monitor;
  const auto snapshot = nlohmann::json::parse(monitor.substr(monitor.find('{')), nullptr, false);
  EXPECT_EQ(snapshot["supervisor"]["mode"], "COOPERATIVE") << monitor;
  EXPECT_EQ(snapshot["standby"]["state"], "watching") << monitor;

  // The graph's operator gateway names each command's writer by its certificate, whether it
  // accepts the command or refuses it (here: signed with another key).
  std::string to_graph;
  EXPECT_EQ(run_cli({"command", "mode", "cooperative", "--operator", "alice", "--key", run.key_path, "--config",
                     run.system_yaml},
                    to_graph, 20),
            0)
      << to_graph;
  EXPECT_NE(verdict_from(to_graph, "graph").find("from alice (CN=alice,OU=operator,O=tractor-7) accepted"), std::string::npos)
      << to_graph;
  EXPECT_EQ(run_cli({"command", "mode", "centralized", "--operator", "alice", "--key", run.wrong_key_path, "--config",
                     run.system_yaml},
                    to_graph, 20),
            1)
      << to_graph;
  EXPECT_NE(verdict_from(to_graph, "graph").find("from alice (CN=alice,OU=operator,O=tractor-7) refused: bad_tag"),
            std::string::npos)
      << to_graph;

  // The spoofers, on the vehicle's domain and partition, from before the kill until after it.
  Child open_spoofer(HITCH_SECURE_NODE, {"-", "0", run.partition, "write", "hitch_control_command", "6", "50"},
                     run.dir + "/spoof-open.out");
  Child monitor_spoofer(HITCH_SECURE_NODE,
                        {security + "/monitor", "0", run.partition, "write", "hitch_control_command", "6", "50"},
                        run.dir + "/spoof-monitor.out");
  ASSERT_TRUE(monitor_spoofer.wait_exit(10));
  EXPECT_EQ(monitor_spoofer.exit_code(), 3) << read_file(monitor_spoofer.log_path());
  EXPECT_NE(read_file(monitor_spoofer.log_path()).find("Not Allowed By Security"), std::string::npos);
  std::this_thread::sleep_for(1s);  // the open spoofer writes at 50 Hz meanwhile
  ASSERT_FALSE(open_spoofer.exited()) << read_file(open_spoofer.log_path());

  const std::int64_t kill_ns = monotonic_ns();
  graph.kill_and_wait(SIGKILL);
  std::this_thread::sleep_for(1500ms);
  const std::string log_after_kill = read_file(run.dir + "/supervisor.log");
  const auto lost = first_event(log_after_kill, "controller_lost");
  ASSERT_TRUE(lost.is_object()) << "no controller_lost while the spoofer writes:\n" << log_after_kill;
  const double detection_ms = static_cast<double>(lost["t_mono_ns"].get<std::int64_t>() - kill_ns) * 1e-6;
  EXPECT_GT(detection_ms, 0.0);
  EXPECT_LT(detection_ms, 500.0);
  EXPECT_NE(lost.value("action", "").find("speed valve closed"), std::string::npos) << lost.dump();
  ASSERT_TRUE(open_spoofer.wait_exit(10));
  EXPECT_NE(read_file(open_spoofer.log_path()).find("matched 0"), std::string::npos) << read_file(open_spoofer.log_path());
  std::printf("security on, spoofer writing at 50 Hz: kill -9 to controller_lost %.1f ms (%s)\n", detection_ms,
              lost.value("reason", "").c_str());

  // A granted operator: accepted by the standby, the event names the certificate's subject.
  std::string said;
  run_cli({"command", "stop", "--operator", "alice", "--key", run.key_path, "--config", run.system_yaml}, said, 20);
  EXPECT_NE(said.find("supervisor: command stop #"), std::string::npos) << said;
  EXPECT_NE(said.find("from alice (CN=alice,OU=operator,O=tractor-7) accepted"), std::string::npos) << said;
  // The revoked operator with the files she kept: the handshake fails, no supervisor hears her.
  ::setenv("HITCH_DDS_SECURITY_DIR", (run.dir + "/carol-laptop").c_str(), 1);
  EXPECT_EQ(run_cli({"command", "stop", "--operator", "carol", "--key", run.key_path, "--config", run.system_yaml,
                     "--timeout-s", "3"},
                    said, 20),
            3)
      << said;
  ::setenv("HITCH_DDS_SECURITY_DIR", security.c_str(), 1);
  // Her vehicle-side directory (revoked, deny-all) stops her own process at start, naming it.
  EXPECT_EQ(run_cli({"command", "stop", "--operator", "carol", "--key", run.key_path, "--config", run.system_yaml}, said, 20), 2);
  EXPECT_NE(said.find("operator-carol/cert.pem: certificate revoked (subject CN=carol,OU=operator,O=tractor-7"),
            std::string::npos)
      << said;

  ASSERT_TRUE(hil->wait_exit(40)) << "the HIL did not end";
  supervisor.kill_and_wait(SIGTERM);
  const std::string log = read_file(run.dir + "/supervisor.log");
  const auto accepted = first_event(log, "command_accepted");
  ASSERT_TRUE(accepted.is_object()) << log;
  EXPECT_EQ(accepted.value("subject", ""), "CN=alice,OU=operator,O=tractor-7");
  const auto refused = first_event(log, "participant_refused");
  ASSERT_TRUE(refused.is_object()) << "no refusal of the revoked operator in the standby's log:\n" << log;
  EXPECT_EQ(refused.value("subject", ""), "CN=carol,OU=operator,O=tractor-7");
  EXPECT_EQ(refused.value("reason", ""), "certificate revoked");
  const auto rows = read_trace(trace_path);
  ASSERT_GT(rows.size(), 30u);
  EXPECT_LT(moved_over_last(rows, 1.0), 0.01);
  if (!HasFailure()) std::filesystem::remove_all(run.dir);
}

}  // namespace
}  // namespace hitch::system_test
