// The supervisor in its own process watches the controller process by DDS liveliness and
// deadline. kill -9 of the controller must end in the supervisor's own stop frames on the
// CAN bus (speed valve closed, steering held) within 500 ms, and in its log.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "components/operator/key_file.hpp"
#include "framework/can/userspace_can_bus.hpp"
#include "framework/dds/dds_settings.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "tests/dds/dds_test_system.hpp"

namespace hitch::dds_test {
namespace {

using namespace std::chrono_literals;

class SupervisorWatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    system_ = make_test_system("watch");
    std::string error;
    ASSERT_TRUE(operator_io::create_key_file(system_.key_path, error)) << error;
    ASSERT_TRUE(can_bus::load_dbc_file(HITCH_DBC_PATH, database_, error)) << error;
    auto broker = can::CanBroker::open(can::CanBrokerConfig{system_.can_socket, 8, 16, 1});
    ASSERT_TRUE(broker.broker) << broker.error;
    broker_ = std::move(broker.broker);
    auto observer = can::UserspaceCanClient::connect(system_.can_socket, "observer");
    ASSERT_TRUE(observer.client) << observer.error;
    observer_ = std::move(observer.client);
  }
  void TearDown() override {
    observer_.reset();
    broker_.reset();
    remove_test_system(system_);
  }

  // Services the broker for duration_ns; returns the first StandbySpeedValveCmd frame seen and
  // the time it was seen, or false (the standby's stop has ids of its own: 240..242).
  bool watch_bus(std::int64_t duration_ns, can_frame& valve, can_frame& tractor, std::int64_t& seen_ns) {
    const std::int64_t end = monotonic_ns() + duration_ns;
    bool have_valve = false, have_tractor = false;
    while (monotonic_ns() < end && !(have_valve && have_tractor)) {
      broker_->wait(2);
      broker_->service(monotonic_ns());
      can::CanReceived received;
      while (observer_->receive(received) == can::CanIoStatus::kOk) {
        if (received.frame.can_id == 242 && !have_valve) {
          valve = received.frame;
          seen_ns = monotonic_ns();
          have_valve = true;
        }
        if (received.frame.can_id == 240 && !have_tractor) {
          tractor = received.frame;
          have_tractor = true;
        }
      }
    }
    return have_valve && have_tractor;
  }

  double signal(const can_frame& frame, const char* signal_name) {
    const can_bus::MessageDef* message = database_.find(frame.can_id);
    std::vector<double> values(message->signals.size());
    can_bus::decode_signals(*message, frame, values);
    return values[static_cast<std::size_t>(message->signal_index(signal_name))];
  }

  std::string log_text() {
    std::ifstream in(system_.log_path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  TestSystem system_;
  can_bus::CanDatabase database_;
  std::unique_ptr<can::CanBroker> broker_;
  std::unique_ptr<can::UserspaceCanClient> observer_;
};

TEST_F(SupervisorWatchTest, KillNineOfControllerEndsInStopFramesWithin500ms) {
  ChildProcess supervisor({"supervisor", system_.config_path, "8"});
  ChildProcess controller({"controller", system_.config_path});
  ASSERT_TRUE(supervisor.running() && controller.running());
  can_frame valve{}, tractor{};
  std::int64_t seen_ns = 0;
  // While the controller lives the supervisor leaves the bus to it.
  EXPECT_FALSE(watch_bus(1'500'000'000, valve, tractor, seen_ns)) << "stop frames while the controller was alive";
  ASSERT_NE(log_text().find("\"state\":\"alive\""), std::string::npos) << log_text();

  const std::int64_t killed_ns = monotonic_ns();
  controller.signal_and_wait(SIGKILL);
  ASSERT_TRUE(watch_bus(2'000'000'000, valve, tractor, seen_ns)) << "no stop frames after kill -9\n" << log_text();
  const double detected_ms = static_cast<double>(seen_ns - killed_ns) * 1e-6;
  std::printf("kill -9 to first stop frame: %.1f ms\n", detected_ms);
  EXPECT_LT(detected_ms, 500.0);
  RecordProperty("kill_to_stop_frame_ms", std::to_string(detected_ms));
  EXPECT_EQ(signal(valve, "ValveOpeningCmd"), 0.0);
  EXPECT_EQ(signal(valve, "Enable"), 1.0);
  EXPECT_NEAR(signal(tractor, "SteerAngleCmd"), 0.15, 1e-4);  // held at the last command

  supervisor.signal_and_wait(SIGTERM);
  const std::string log = log_text();
  EXPECT_NE(log.find("\"event\":\"controller_lost\""), std::string::npos) << log;
  EXPECT_NE(log.find("standby stop: speed valve closed, steering held"), std::string::npos) << log;
}

TEST_F(SupervisorWatchTest, SilentButLiveControllerIsCaughtByTheDeadline) {
  // This process listens to the controller too, to know when its last command was written
  // (the command's stamp is the writer's CLOCK_MONOTONIC, the same clock on this machine).
  std::string error;
  const auto settings = dds::load_dds_settings(system_.config_path, error);
  ASSERT_TRUE(settings) << error;
  // Listens as the standby does (with security on, the standby's identity may read commands).
  auto opened = dds::Participant::open(*settings, "standby");
  ASSERT_TRUE(opened.participant) << opened.error;
  const auto* port = settings->find_subscribe("supervisor.controller_command");
  const dds_entity_t listener = opened.participant->reader(
      opened.participant->topic(dds::TopicType<hitch_msg_ControlCommand>::descriptor(), port->topic, error),
      settings->profile(*port), error);
  ASSERT_GT(listener, 0) << error;

  ChildProcess supervisor({"supervisor", system_.config_path, "8"});
  // Writes for 1.5 s, then lives on without writing: its liveliness stays, its commands stop.
  ChildProcess controller({"controller", system_.config_path, "1.5"});
  can_frame valve{}, tractor{};
  std::int64_t seen_ns = 0;
  ASSERT_FALSE(watch_bus(1'200'000'000, valve, tractor, seen_ns)) << "stop frames while the controller was writing";
  ASSERT_TRUE(watch_bus(3'000'000'000, valve, tractor, seen_ns)) << "no stop frames after the controller fell silent\n"
                                                                 << log_text();
  hitch_msg_ControlCommand last{};
  void* samples[1] = {&last};
  dds_sample_info_t info{};
  ASSERT_EQ(dds_read(listener, samples, &info, 1, 1), 1);  // depth 1: the last command
  const double detected_ms = static_cast<double>(seen_ns - last.stamp_ns) * 1e-6;
  std::printf("last command to first stop frame: %.1f ms\n", detected_ms);
  EXPECT_LT(detected_ms, 500.0);
  EXPECT_EQ(signal(valve, "ValveOpeningCmd"), 0.0);
  supervisor.signal_and_wait(SIGTERM);
  EXPECT_NE(log_text().find("\"reason\":\"deadline_missed\""), std::string::npos) << log_text();
}

TEST_F(SupervisorWatchTest, NoStopFramesWhileNoControllerWasEverSeen) {
  ChildProcess supervisor({"supervisor", system_.config_path, "3"});
  can_frame valve{}, tractor{};
  std::int64_t seen_ns = 0;
  EXPECT_FALSE(watch_bus(1'000'000'000, valve, tractor, seen_ns));
  supervisor.signal_and_wait(SIGTERM);
  EXPECT_EQ(log_text().find("controller_lost"), std::string::npos);
}

}  // namespace
}  // namespace hitch::dds_test
