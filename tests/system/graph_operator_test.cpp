// The vehicle graph against the real-time HIL, alone (no standby supervisor): hitch monitor
// shows its mode and tracking error; an operator command signed with the right key is accepted
// by the graph, one with another key is refused as bad_tag.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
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
    graph_ = std::make_unique<Child>(std::vector<std::string>{"run", "--deployment", run_.graph_yaml, "--io-base", run_.hil_out,
                                                              "--out", run_.dir + "/run", "--dbc", HITCH_DBC_PATH, "--key",
                                                              run_.key_path, "--run-for-s", "8"},
                                     run_.dir + "/graph.log");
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

}  // namespace
}  // namespace hitch::system_test
