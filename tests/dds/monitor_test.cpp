// hitch monitor's view of a running system: the standby supervisor and a controller in
// processes of their own, the monitor here. Its snapshot shows the standby's state, the
// controller's figures and, after the controller is killed, the standby stop with its fault;
// the graph's status (on its own topic, from another process) stays apart from the standby's.
#include <gtest/gtest.h>

#include <thread>

#include "components/operator/key_file.hpp"
#include "app/operator/monitor_snapshot.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "framework/can/userspace_can_bus.hpp"
#include "tests/dds/dds_test_system.hpp"

namespace hitch::dds_test {
namespace {

using namespace std::chrono_literals;

TEST(DdsMonitorTest, SnapshotShowsModeControllerFiguresAndStandbyStop) {
  const TestSystem system = make_test_system("monitor");
  std::string error;
  ASSERT_TRUE(operator_io::create_key_file(system.key_path, error)) << error;
  auto settings = dds::load_dds_settings(system.config_path, error);
  ASSERT_TRUE(settings) << error;
  auto broker = can::CanBroker::open(can::CanBrokerConfig{system.can_socket, 8, 16, 1});
  ASSERT_TRUE(broker.broker) << broker.error;
  std::atomic<bool> done{false};
  std::thread bus([&] {
    while (!done.load()) {
      broker.broker->wait(5);
      broker.broker->service(monotonic_ns());
    }
  });
  operator_io::MonitorView view;
  ASSERT_TRUE(view.open(*settings, error)) << error;
  ChildProcess supervisor({"supervisor", system.config_path, "10"});
  ChildProcess controller({"controller", system.config_path});

  auto wait_for = [&](auto&& condition) {
    for (int i = 0; i < 1000; ++i) {  // 10 s at most
      view.poll();
      if (condition(view.snapshot())) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  };
  EXPECT_TRUE(wait_for([](const nlohmann::json& s) { return s.contains("command") && !s["standby"].is_null(); }))
      << view.snapshot().dump();
  nlohmann::json snapshot = view.snapshot();
  EXPECT_EQ(snapshot["standby"]["mode"], "IDLE");
  EXPECT_EQ(snapshot["standby"]["state"], "watching");
  EXPECT_TRUE(snapshot["supervisor"].is_null());  // no graph runs here
  EXPECT_DOUBLE_EQ(snapshot["command"]["tractor_steer_rad"].get<double>(), 0.15);
  EXPECT_TRUE(snapshot.contains("solver"));

  // A graph's status on the graph's topic (the standby's has its own), from a process with the
  // graph's identity, shown as "supervisor".
  ChildProcess graph({"graph-status", system.config_path, "DECENTRALIZED", "10"});
  EXPECT_TRUE(wait_for([&](const nlohmann::json& s) {
    return s["supervisor"].is_object() && s["supervisor"]["mode"] == "DECENTRALIZED";
  })) << view.snapshot().dump();
  EXPECT_EQ(view.snapshot()["standby"]["mode"], "IDLE");

  controller.signal_and_wait(SIGKILL);
  EXPECT_TRUE(wait_for([](const nlohmann::json& s) { return s["standby"]["mode"] == "STOPPED"; }))
      << view.snapshot().dump();
  snapshot = view.snapshot();
  EXPECT_EQ(snapshot["standby"]["standby_stop_active"], true);
  EXPECT_EQ(snapshot["standby"]["state"], "stopping");
  ASSERT_EQ(snapshot["standby"]["faults"].size(), 1u);
  EXPECT_EQ(snapshot["standby"]["faults"][0]["fault"], "controller_lost");
  EXPECT_EQ(snapshot["supervisor"]["mode"], "DECENTRALIZED");  // the standby's stop did not overwrite it
  EXPECT_NE(view.render_text(false).find("standby supervisor STOPPING the vehicle"), std::string::npos);
  EXPECT_FALSE(snapshot["events"].empty());

  supervisor.signal_and_wait(SIGTERM);
  done.store(true);
  bus.join();
  remove_test_system(system);
}

}  // namespace
}  // namespace hitch::dds_test
