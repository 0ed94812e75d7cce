// The vehicle graph against the real-time HIL, alone (no standby supervisor): hitch monitor
// shows its mode and tracking error; an operator command signed with the right key is accepted
// by the graph and changes its mode (mode decentralized, stop), one with another key is refused
// as bad_tag and changes nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/system/system_processes.hpp"

namespace hitch::system_test {
namespace {

using namespace std::chrono_literals;

class GraphAloneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = make_system_run("alone");
    std::string out;
    ASSERT_EQ(run_cli({"command", "keygen", "--key", run_.key_path}, out, 10), 0) << out;
    ASSERT_EQ(run_cli({"command", "keygen", "--key", run_.wrong_key_path}, out, 10), 0) << out;
    if (const auto why = start_hil(run_, hil_)) {
      if (why->rfind("unsupported", 0) == 0) GTEST_SKIP() << *why;
      FAIL() << *why;
    }
  }

  void start_graph(const char* run_for_s) {
    graph_ = std::make_unique<Child>(std::vector<std::string>{"run", "--deployment", run_.graph_yaml, "--io-base", run_.hil_out,
                                                              "--out", run_.dir + "/run", "--dbc", HITCH_DBC_PATH, "--key",
                                                              run_.key_path, "--run-for-s", run_for_s},
                                     run_.dir + "/graph.log");
  }

  // Polls hitch monitor --once --json until the graph's mode is one of `modes` (at most
  // timeout_s); the last snapshot, or null when none could be read.
  nlohmann::json wait_for_mode(const std::set<std::string>& modes, double timeout_s) {
    nlohmann::json last;
    const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
    while (monotonic_ns() < end) {
      std::string out;
      const int code =
          run_cli({"monitor", "--once", "--json", "--config", run_.system_yaml, "--period-s", "0.1"}, out, 10);
      if (code == 0 && out.find('{') != std::string::npos) {
        const auto snapshot = nlohmann::json::parse(out.substr(out.find('{')), nullptr, false);
        if (snapshot.is_object()) last = snapshot;
        if (snapshot.is_object() && snapshot["supervisor"].is_object() &&
            modes.count(snapshot["supervisor"].value("mode", "")) > 0) {
          return snapshot;
        }
      }
      std::this_thread::sleep_for(50ms);
    }
    return last;
  }

  // The distinct event texts a live monitor logged (for a failure's message: why the mode changed).
  static std::string events_seen(const std::string& monitor_log) {
    std::set<std::string> seen;
    std::string out;
    std::istringstream lines(read_file(monitor_log));
    std::string line;
    while (std::getline(lines, line)) {
      const auto snapshot = nlohmann::json::parse(line, nullptr, false);
      if (!snapshot.is_object() || !snapshot["events"].is_array()) continue;
      for (const auto& event : snapshot["events"]) {
        const std::string text = event.value("source", "") + ": " + event.value("text", "");
        if (seen.insert(text).second) out += text + "\n";
      }
    }
    return out;
  }

  static std::string mode_of(const nlohmann::json& snapshot) {
    return snapshot.is_object() && snapshot["supervisor"].is_object() ? snapshot["supervisor"].value("mode", "") : "";
  }

  void TearDown() override {
    graph_.reset();
    hil_.reset();
    if (!HasFailure()) std::filesystem::remove_all(run_.dir);  // kept for diagnosis when a test failed
  }

  SystemRun run_;
  std::unique_ptr<Child> hil_;
  std::unique_ptr<Child> graph_;
};

TEST_F(GraphAloneTest, MonitorOnceJsonShowsTheGraphsModeAndTrackingError) {
  start_graph("8");
  nlohmann::json snapshot;
  // Once the stack has started (both fixes and a hitch angle), the mode is the nominal one.
  for (int i = 0; i < 20; ++i) {
    std::string out;
    const int code = run_cli({"monitor", "--once", "--json", "--config", run_.system_yaml}, out, 10);
    if (code == 0 && out.find('{') != std::string::npos) {
      snapshot = nlohmann::json::parse(out.substr(out.find('{')), nullptr, false);
      if (snapshot.is_object() && snapshot["supervisor"]["mode"] == "COOPERATIVE") break;
    }
    std::this_thread::sleep_for(200ms);
  }
  ASSERT_TRUE(snapshot.is_object()) << read_file(graph_->log_path());
  EXPECT_EQ(snapshot["supervisor"]["mode"], "COOPERATIVE") << snapshot.dump();
  EXPECT_FALSE(snapshot["supervisor"]["standby_stop_active"].get<bool>());
  ASSERT_TRUE(snapshot["tracking_error_m"]["tractor"].is_number()) << snapshot.dump();
  EXPECT_LT(snapshot["tracking_error_m"]["tractor"].get<double>(), 0.3);
  EXPECT_LT(snapshot["tracking_error_m"]["trailer"].get<double>(), 0.3);
  EXPECT_GT(snapshot["command"]["speed_mps"].get<double>(), 0.5);
}

TEST_F(GraphAloneTest, CommandSignedWithTheKeyIsAcceptedAndOneWithAnotherKeyIsRefusedAsBadTag) {
  start_graph("8");
  std::string accepted;
  EXPECT_EQ(run_cli({"command", "ack", "--config", run_.system_yaml, "--key", run_.key_path, "--timeout-s", "5"}, accepted, 10), 0)
      << accepted;
  EXPECT_NE(accepted.find("accepted"), std::string::npos) << accepted;
  std::string refused;
  EXPECT_EQ(run_cli({"command", "stop", "--config", run_.system_yaml, "--key", run_.wrong_key_path, "--timeout-s", "5"}, refused,
                    10),
            1)
      << refused;
  EXPECT_NE(refused.find("bad_tag"), std::string::npos) << refused;
  // The graph counted both (its summary, written when --run-for-s ends).
  ASSERT_TRUE(graph_->wait_exit(15));
  const auto summary = nlohmann::json::parse(read_file(run_.dir + "/run/run-summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << read_file(graph_->log_path());
  EXPECT_EQ(summary["operator_accepted"], 1);
  EXPECT_EQ(summary["operator_refused"], 1);
}

TEST_F(GraphAloneTest, ModeDecentralizedAndStopSignedWithTheKeyChangeTheModeAndABadTagChangesNothing) {
  start_graph("11");
  // A live monitor from the start: its events say why, if the mode is not what a step expects.
  Child monitor({"monitor", "--json", "--period-s", "0.2", "--config", run_.system_yaml}, run_.dir + "/monitor.jsonl");
  const auto cooperative = wait_for_mode({"COOPERATIVE"}, 10);
  ASSERT_EQ(mode_of(cooperative), "COOPERATIVE") << cooperative.dump() << "\nevents:\n" << events_seen(monitor.log_path())
                                                 << read_file(graph_->log_path());

  std::string out;
  ASSERT_EQ(run_cli({"command", "mode", "centralized", "--config", run_.system_yaml, "--key", run_.wrong_key_path,
                     "--timeout-s", "5"},
                    out, 10),
            1)
      << out;
  EXPECT_NE(out.find("bad_tag"), std::string::npos) << out;
  // The refused command changed nothing: the graph's status still says COOPERATIVE.
  EXPECT_EQ(mode_of(wait_for_mode({"CENTRALIZED"}, 1.0)), "COOPERATIVE");

  const std::int64_t sent_ns = monotonic_ns();
  ASSERT_EQ(run_cli({"command", "mode", "decentralized", "--config", run_.system_yaml, "--key", run_.key_path,
                     "--timeout-s", "5"},
                    out, 10),
            0)
      << out;
  EXPECT_NE(out.find("accepted"), std::string::npos) << out;
  const auto decentralized = wait_for_mode({"DECENTRALIZED"}, 5);
  ASSERT_EQ(mode_of(decentralized), "DECENTRALIZED") << decentralized.dump() << "\nevents:\n" << events_seen(monitor.log_path());
  std::printf("hitch command mode decentralized to the mode in hitch monitor --once: %.2f s (polled)\n",
              static_cast<double>(monotonic_ns() - sent_ns) * 1e-9);

  ASSERT_EQ(run_cli({"command", "stop", "--config", run_.system_yaml, "--key", run_.key_path, "--timeout-s", "5"}, out, 10), 0)
      << out;
  const auto stopping = wait_for_mode({"SAFE_STOP", "STOPPED"}, 5);
  ASSERT_TRUE(mode_of(stopping) == "SAFE_STOP" || mode_of(stopping) == "STOPPED")
      << stopping.dump() << "\nevents:\n" << events_seen(monitor.log_path());
  // Until resumed the stop is latched: a mode request does not drive the vehicle again.
  ASSERT_EQ(run_cli({"command", "mode", "cooperative", "--config", run_.system_yaml, "--key", run_.key_path,
                     "--timeout-s", "5"},
                    out, 10),
            0)
      << out;
  const auto still = wait_for_mode({"COOPERATIVE"}, 1.0);
  EXPECT_TRUE(mode_of(still) == "SAFE_STOP" || mode_of(still) == "STOPPED") << still.dump();
}

}  // namespace
}  // namespace hitch::system_test
