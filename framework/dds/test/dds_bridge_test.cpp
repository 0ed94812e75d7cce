#include "framework/dds/dds_bridge.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/support/allocation_counter.hpp"

namespace hitch::dds {
namespace {

using namespace std::chrono_literals;

// ctest runs each test in its own process, possibly in parallel: a domain and partition per
// process keep them apart.
std::uint32_t test_domain() { return 1 + static_cast<std::uint32_t>(::getpid()) % 200; }
std::string test_partition() { return "bridge-test-" + std::to_string(::getpid()); }

bool wait_until_matched(dds_entity_t writer, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  dds_publication_matched_status_t status{};
  while (std::chrono::steady_clock::now() < until) {
    if (dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK && status.current_count > 0) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

class DdsBridgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = Participant::open(test_domain(), test_partition());
    ASSERT_TRUE(opened.participant) << opened.error;
    participant_ = std::move(opened.participant);
    profile_.reliability = Reliability::reliable;
    profile_.history = HistoryKind::keep_last;
    profile_.history_depth = 16;
  }
  std::unique_ptr<Participant> participant_;
  QosProfile profile_;
};

TEST(DdsLoopbackConfigTest, IsLoopbackUnicastWithAtLeast32ParticipantIndices) {
  const std::string xml = loopback_config_xml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"), std::string::npos);
}

TEST(DdsParticipantTest, RefusesDomainOutsideCycloneRange) {
  const auto opened = Participant::open(231, "x");
  EXPECT_FALSE(opened.participant);
  EXPECT_EQ(opened.error, "DDS: domain id 231 is outside 0..230");
}

TEST_F(DdsBridgeTest, SampleCrossesFromRealTimeSideToReaderWithoutRealTimeAllocation) {
  DdsBridge bridge(*participant_, 1ms);
  std::string error;
  auto* publisher = bridge.add_publisher<hitch_msg_ControlCommand>("bridge_command", profile_, 8, error);
  ASSERT_NE(publisher, nullptr) << error;
  auto* subscriber = bridge.add_subscriber<hitch_msg_ControlCommand>("bridge_command", profile_, 8, error);
  ASSERT_NE(subscriber, nullptr) << error;
  ASSERT_TRUE(bridge.start(error)) << error;
  // A volatile writer drops what it writes before the reader matches: wait for the match
  // rather than sleep a guessed time (ctest runs other DDS processes beside this one).
  ASSERT_TRUE(wait_until_matched(publisher->entity(), 5s));

  hitch_msg_ControlCommand command{};
  command.sample = 42;
  command.tractor_steer_rad = 0.125;
  hitch_msg_ControlCommand received{};
  bool got = false;
  std::size_t allocations = 0;
  {
    testing::AllocationCounter counter;
    const bool pushed = publisher->publish(command);
    for (int i = 0; i < 2000 && !got; ++i) {
      got = subscriber->try_take(received);
      bridge.heartbeat();
      if (!got) std::this_thread::yield();
    }
    allocations = counter.allocations();
    EXPECT_TRUE(pushed);
  }
  for (int i = 0; i < 200 && !got; ++i) {
    std::this_thread::sleep_for(5ms);
    got = subscriber->try_take(received);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(received.sample, 42u);
  EXPECT_DOUBLE_EQ(received.tractor_steer_rad, 0.125);
  EXPECT_EQ(allocations, 0u);
  // Local delivery happens inside dds_write, so the reader can hold the sample before the
  // writer thread has returned from dds_write and counted it.
  for (int i = 0; i < 1000 && publisher->counts().transferred.load() == 0; ++i) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(publisher->counts().transferred.load(), 1u);
}

TEST_F(DdsBridgeTest, FullQueueRefusesAndCountsInsteadOfBlocking) {
  DdsBridge bridge(*participant_, 1ms);  // not started: nothing drains the queue
  std::string error;
  auto* publisher = bridge.add_publisher<hitch_msg_Event>("bridge_event", profile_, 2, error);
  ASSERT_NE(publisher, nullptr) << error;
  hitch_msg_Event event{};
  EXPECT_TRUE(publisher->publish(event));
  EXPECT_TRUE(publisher->publish(event));
  EXPECT_FALSE(publisher->publish(event));
  EXPECT_EQ(publisher->counts().queue_full.load(), 1u);
  EXPECT_EQ(publisher->counts().queued.load(), 2u);
}

TEST_F(DdsBridgeTest, RefusesEndpointsAfterStart) {
  DdsBridge bridge(*participant_, 1ms);
  std::string error;
  ASSERT_TRUE(bridge.start(error)) << error;
  EXPECT_EQ(bridge.add_publisher<hitch_msg_Event>("bridge_late", profile_, 2, error), nullptr);
  EXPECT_EQ(error, "DDS bridge: endpoints must be added before start()");
}

TEST_F(DdsBridgeTest, LivelinessFollowsTheRealTimeHeartbeatNotTheBridgeThread) {
  QosProfile manual = profile_;
  manual.liveliness = LivelinessKind::manual_by_participant;
  manual.lease_s = 0.2;
  DdsBridge bridge(*participant_, 10ms);
  std::string error;
  auto* publisher = bridge.add_publisher<hitch_msg_ControlCommand>("bridge_live", manual, 8, error);
  ASSERT_NE(publisher, nullptr) << error;
  ASSERT_TRUE(bridge.start(error)) << error;
  // The watcher is another participant, as the supervisor would be.
  auto watcher = Participant::open(test_domain(), test_partition());
  ASSERT_TRUE(watcher.participant) << watcher.error;
  const dds_entity_t topic = watcher.participant->topic(TopicType<hitch_msg_ControlCommand>::descriptor(), "bridge_live", error);
  const dds_entity_t reader = watcher.participant->reader(topic, manual, error);
  ASSERT_GT(reader, 0) << error;
  dds_set_status_mask(reader, DDS_LIVELINESS_CHANGED_STATUS);
  dds_liveliness_changed_status_t status{};
  for (int i = 0; i < 100 && status.alive_count == 0; ++i) {  // the real-time side steps
    bridge.heartbeat();
    std::this_thread::sleep_for(10ms);
    dds_get_liveliness_changed_status(reader, &status);
  }
  ASSERT_EQ(status.alive_count, 1u);
  // The real-time side hangs; the bridge thread still runs but must stop asserting.
  for (int i = 0; i < 100 && status.alive_count == 1; ++i) {
    std::this_thread::sleep_for(10ms);
    dds_get_liveliness_changed_status(reader, &status);
  }
  EXPECT_EQ(status.alive_count, 0u);
  EXPECT_GT(bridge.loops(), 0u);
}

}  // namespace
}  // namespace hitch::dds

namespace hitch::dds {
namespace {

// Threads of this process whose scheduling policy (field 41 of /proc/self/task/*/stat) is FIFO.
int fifo_threads() {
  int count = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    std::istringstream fields(stat.substr(stat.rfind(')') + 2));  // field 3 on
    std::string field;
    for (int i = 3; i <= 41 && fields >> field; ++i) {
      if (i == 41 && field == "1") ++count;
    }
  }
  return count;
}

TEST_F(DdsBridgeTest, BridgeThreadsRunUnderSchedFifoWhereAllowedOrSayWhy) {
  DdsBridge bridge(*participant_, 20ms);
  std::string error;
  EXPECT_EQ(bridge.set_fifo_priority(5).size(), 1u);  // before start: nothing to set
  ASSERT_TRUE(bridge.start(error)) << error;
  const int before = fifo_threads();
  const auto warnings = bridge.set_fifo_priority(5);
  if (warnings.empty()) {
    EXPECT_EQ(fifo_threads(), before + 2);
  } else {
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_NE(warnings[0].find("refused"), std::string::npos) << warnings[0];
    EXPECT_EQ(fifo_threads(), before);
  }
  bridge.stop();
}

}  // namespace
}  // namespace hitch::dds
