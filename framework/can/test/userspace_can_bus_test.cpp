#include "framework/can/userspace_can_bus.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace hitch::can {
namespace {

std::string socket_path(const char* tag) {
  return "/tmp/hitch-can-" + std::to_string(::getpid()) + "-" + tag + ".sock";
}

std::int64_t test_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Services the broker until pred() holds or about two seconds pass.
template <typename Pred>
bool pump_until(CanBroker& broker, Pred pred) {
  for (int i = 0; i < 2000; ++i) {
    broker.service(test_now_ns());
    if (pred()) return true;
    broker.wait(1);
  }
  return false;
}

can_frame data_frame(std::uint32_t id, std::uint8_t value) {
  can_frame f{};
  f.can_id = id;
  f.len = 1;
  f.data[0] = value;
  return f;
}

TEST(UserspaceCanBusTest, FramesCrossBetweenProcesses) {
  const std::string path = socket_path("fork");
  CanBrokerOpenResult opened = CanBroker::open({path, 4, 16, 0});
  ASSERT_NE(opened.broker, nullptr) << opened.error;
  CanBroker& broker = *opened.broker;
  // The controller joins first, so it hears every frame the sensor sends.
  UserspaceCanOpenResult controller = UserspaceCanClient::connect(path, "controller");
  ASSERT_NE(controller.client, nullptr) << controller.error;
  ASSERT_TRUE(pump_until(broker, [&] { return broker.has_client("controller"); }));

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The sensor node: sends ten hitch-angle frames, then waits for one command and exits
    // with its first byte, so the parent sees the frame crossed back too.
    UserspaceCanOpenResult node = UserspaceCanClient::connect(path, "hitch_sensor");
    if (node.client == nullptr) ::_exit(100);
    for (int i = 0; i < 10; ++i) {
      while (node.client->send(data_frame(0x120, static_cast<std::uint8_t>(i))) == CanIoStatus::kWouldBlock) {
      }
    }
    CanReceived command;
    for (int tries = 0; tries < 5000; ++tries) {
      node.client->wait_readable(1);
      if (node.client->receive(command) == CanIoStatus::kOk) ::_exit(command.frame.data[0]);
    }
    ::_exit(101);
  }

  int received = 0;
  int next_expected = 0;
  pump_until(broker, [&] {
    CanReceived got;
    while (controller.client->receive(got) == CanIoStatus::kOk) {
      EXPECT_EQ(got.frame.can_id, 0x120u);
      EXPECT_EQ(got.frame.data[0], next_expected);
      next_expected = got.frame.data[0] + 1;
      ++received;
    }
    return next_expected == 10;
  });
  EXPECT_EQ(received, 10);
  ASSERT_EQ(controller.client->send(data_frame(0x100, 42)), CanIoStatus::kOk);
  int status = 0;
  pump_until(broker, [&] { return ::waitpid(child, &status, WNOHANG) == child; });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 42);
}

TEST(UserspaceCanBusTest, BrokerStampsFramesWithItsTime) {
  const std::string path = socket_path("stamp");
  CanBrokerOpenResult opened = CanBroker::open({path, 4, 16, 0});
  ASSERT_NE(opened.broker, nullptr) << opened.error;
  UserspaceCanOpenResult a = UserspaceCanClient::connect(path, "a");
  UserspaceCanOpenResult b = UserspaceCanClient::connect(path, "b");
  ASSERT_NE(a.client, nullptr);
  ASSERT_NE(b.client, nullptr);
  opened.broker->service(1);
  ASSERT_TRUE(opened.broker->has_client("a") && opened.broker->has_client("b"));
  ASSERT_EQ(a.client->send(data_frame(0x130, 5)), CanIoStatus::kOk);
  opened.broker->service(123'456);
  CanReceived got;
  ASSERT_EQ(b.client->receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.timestamp_ns, 123'456);
  EXPECT_EQ(a.client->receive(got), CanIoStatus::kWouldBlock);
}

TEST(UserspaceCanBusTest, BusOffReachesTheNodeAsErrorFrame) {
  const std::string path = socket_path("busoff");
  CanBrokerOpenResult opened = CanBroker::open({path, 4, 16, 0});
  ASSERT_NE(opened.broker, nullptr) << opened.error;
  CanBroker& broker = *opened.broker;
  UserspaceCanOpenResult steer = UserspaceCanClient::connect(path, "tractor_steer");
  UserspaceCanOpenResult controller = UserspaceCanClient::connect(path, "controller");
  ASSERT_NE(steer.client, nullptr);
  ASSERT_NE(controller.client, nullptr);
  broker.service(0);
  ASSERT_TRUE(broker.inject_bus_off("tractor_steer", 1'000, 50'000));
  EXPECT_FALSE(broker.inject_bus_off("nobody", 1'000, 50'000));
  CanReceived got;
  // Warning, passive, bus-off: the kernel's state changes, in order.
  ASSERT_EQ(steer.client->receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.error_warning);
  ASSERT_EQ(steer.client->receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.error_passive);
  ASSERT_EQ(steer.client->receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.bus_off);
  EXPECT_EQ(steer.client->bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(steer.client->send(data_frame(0x110, 1)), CanIoStatus::kBusOff);
  // The restart (restart-ms 20), stamped when it happened.
  broker.service(20'001'000 + 5'000);
  ASSERT_EQ(steer.client->receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.restarted);
  EXPECT_EQ(got.timestamp_ns, 20'001'000);
  EXPECT_EQ(steer.client->bus_state(), CanBusState::kErrorActive);
  // Inside the 128 x 11 bit wait the controller does not send: the frame is lost.
  ASSERT_EQ(steer.client->send(data_frame(0x110, 2)), CanIoStatus::kOk);
  broker.service(20'001'000 + 1'000'000);
  EXPECT_EQ(controller.client->receive(got), CanIoStatus::kWouldBlock);
  EXPECT_EQ(broker.counts().refused_bus_off, 1u);
  broker.service(20'001'000 + 2'816'000);
  ASSERT_EQ(steer.client->send(data_frame(0x110, 3)), CanIoStatus::kOk);
  broker.service(20'001'000 + 2'900'000);
  ASSERT_EQ(controller.client->receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.data[0], 3);
}

TEST(UserspaceCanBusTest, DroppedAndDelayedFramesFollowTheRules) {
  const std::string path = socket_path("faults");
  CanBrokerOpenResult opened = CanBroker::open({path, 4, 16, 9});
  ASSERT_NE(opened.broker, nullptr) << opened.error;
  CanBroker& broker = *opened.broker;
  ASSERT_TRUE(broker.faults().add_rule({0x120, 1.0, 0.0, 0.0, 0}));
  ASSERT_TRUE(broker.faults().add_rule({0x130, 0.0, 0.0, 1.0, 10'000}));
  UserspaceCanOpenResult a = UserspaceCanClient::connect(path, "a");
  UserspaceCanOpenResult b = UserspaceCanClient::connect(path, "b");
  broker.service(0);
  ASSERT_EQ(a.client->send(data_frame(0x120, 1)), CanIoStatus::kOk);
  ASSERT_EQ(a.client->send(data_frame(0x130, 2)), CanIoStatus::kOk);
  broker.service(1'000);
  CanReceived got;
  EXPECT_EQ(b.client->receive(got), CanIoStatus::kWouldBlock);
  broker.service(11'000);
  ASSERT_EQ(b.client->receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.can_id, 0x130u);
  EXPECT_EQ(got.timestamp_ns, 11'000);
  EXPECT_EQ(broker.faults().counts().dropped, 1u);
  EXPECT_EQ(broker.faults().counts().delayed, 1u);
}

TEST(UserspaceCanBusTest, ClientReportsClosedBroker) {
  const std::string path = socket_path("closed");
  CanBrokerOpenResult opened = CanBroker::open({path, 4, 16, 0});
  ASSERT_NE(opened.broker, nullptr) << opened.error;
  UserspaceCanOpenResult a = UserspaceCanClient::connect(path, "a");
  ASSERT_NE(a.client, nullptr);
  opened.broker->service(0);
  opened.broker.reset();
  CanReceived got;
  EXPECT_EQ(a.client->receive(got), CanIoStatus::kClosed);
}

TEST(UserspaceCanBusTest, ConnectFailsClearlyWithoutBroker) {
  const UserspaceCanOpenResult a = UserspaceCanClient::connect(socket_path("none"), "a");
  EXPECT_EQ(a.client, nullptr);
  EXPECT_NE(a.error.find("connect to"), std::string::npos) << a.error;
}

}  // namespace
}  // namespace hitch::can
