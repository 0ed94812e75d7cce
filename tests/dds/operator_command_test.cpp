// Operator commands from this process to the supervisor process over DDS: a signed fresh
// command is accepted; a wrong key, a replayed sequence number and an out-of-range mode are
// refused, each with its reason in the supervisor's log and in its event.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "app/operator/command_sender.hpp"
#include "framework/can/userspace_can_bus.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "framework/dds/writer_identity.hpp"
#include "tests/dds/dds_test_system.hpp"

namespace hitch::dds_test {
namespace {

using namespace std::chrono_literals;
using operator_io::CommandOutcome;

class OperatorCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    system_ = make_test_system("command");
    std::string error;
    ASSERT_TRUE(operator_io::create_key_file(system_.key_path, error)) << error;
    ASSERT_TRUE(operator_io::load_key_file(system_.key_path, key_, error)) << error;
    auto settings = dds::load_dds_settings(system_.config_path, error);
    ASSERT_TRUE(settings) << error;
    settings_ = *settings;
    auto broker = can::CanBroker::open(can::CanBrokerConfig{system_.can_socket, 8, 16, 1});
    ASSERT_TRUE(broker.broker) << broker.error;
    broker_ = std::move(broker.broker);
    supervisor_ = std::make_unique<ChildProcess>(std::vector<std::string>{"supervisor", system_.config_path, "20"});
    // The broker must accept the supervisor's connection while the test waits on DDS.
    broker_thread_ = std::thread([this] {
      while (!done_.load()) {
        broker_->wait(5);
        broker_->service(monotonic_ns());
      }
    });
  }
  void TearDown() override {
    if (supervisor_) supervisor_->signal_and_wait(SIGTERM);
    done_.store(true);
    if (broker_thread_.joinable()) broker_thread_.join();
    broker_.reset();
    remove_test_system(system_);
  }
  CommandOutcome send(hitch_msg_OperatorCommandKind kind, const operator_io::CommandKey& key, const std::string& mode = "") {
    operator_io::CommandRequest request;
    request.kind = kind;
    request.mode = mode;
    request.operator_id = kTestOperator;
    return operator_io::send_operator_command(settings_, key, request);
  }
  std::string log_text() {
    std::ifstream in(system_.log_path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  TestSystem system_;
  operator_io::CommandKey key_;
  dds::DdsSettings settings_;
  std::unique_ptr<can::CanBroker> broker_;
  std::unique_ptr<ChildProcess> supervisor_;
  std::atomic<bool> done_{false};
  std::thread broker_thread_;
};

TEST_F(OperatorCommandTest, SignedStopIsAcceptedAndLogged) {
  const CommandOutcome outcome = send(hitch_msg_COMMAND_STOP, key_);
  EXPECT_EQ(outcome.result, CommandOutcome::Result::kAccepted) << outcome.text;
  EXPECT_NE(log_text().find("\"event\":\"command_accepted\""), std::string::npos) << log_text();
}

TEST_F(OperatorCommandTest, CommandSignedWithAnotherKeyIsRefusedAsBadTag) {
  operator_io::CommandKey wrong = key_;
  wrong.bytes[0] ^= 0x01;
  const CommandOutcome outcome = send(hitch_msg_COMMAND_STOP, wrong);
  EXPECT_EQ(outcome.result, CommandOutcome::Result::kRefused) << outcome.text;
  EXPECT_NE(outcome.text.find("refused: bad_tag"), std::string::npos) << outcome.text;
  EXPECT_NE(log_text().find("\"reason\":\"bad_tag\""), std::string::npos) << log_text();
}

TEST_F(OperatorCommandTest, UnknownModeIsRefusedAsOutOfRange) {
  const CommandOutcome outcome = send(hitch_msg_COMMAND_REQUEST_MODE, key_, "TURBO");
  EXPECT_EQ(outcome.result, CommandOutcome::Result::kRefused) << outcome.text;
  EXPECT_NE(outcome.text.find("refused: out_of_range"), std::string::npos) << outcome.text;
}

TEST_F(OperatorCommandTest, ReplayedCommandIsRefusedAsStaleSequence) {
  // Without DDS Security: an eavesdropper on the domain records a valid command and sends it
  // again, unchanged. With it no stranger reads or writes commands; what is left is the
  // operator's own writer sending an accepted sequence number again (a recording replayed from
  // the operator's laptop), signed with the key.
  auto opened = security_on() ? dds::Participant::open(settings_, std::string("operator-") + kTestOperator)
                              : dds::Participant::open(settings_.domain_id, settings_.partition);
  ASSERT_TRUE(opened.participant) << opened.error;
  std::string error;
  const auto* port = settings_.find_publish("operator.command");
  const dds_entity_t topic = opened.participant->topic(dds::TopicType<hitch_msg_OperatorCommand>::descriptor(), port->topic, error);
  const dds_entity_t recorder = security_on() ? 0 : opened.participant->reader(topic, settings_.profile(*port), error);
  const dds_entity_t writer =
      security_on() ? opened.participant->writer(topic, settings_.profile(*port),
                                                 dds::operator_partition(settings_.partition, kTestOperator), error)
                    : opened.participant->writer(topic, settings_.profile(*port), error);
  ASSERT_GE(recorder, 0) << error;
  ASSERT_GT(writer, 0) << error;
  const CommandOutcome first = send(hitch_msg_COMMAND_STOP, key_);
  ASSERT_EQ(first.result, CommandOutcome::Result::kAccepted) << first.text;
  hitch_msg_OperatorCommand recorded{};
  if (security_on()) {
    dds::copy_bounded(recorded.operator_id, kTestOperator);
    recorded.sequence_number = first.sequence_number;
    recorded.issued_unix_ns = operator_io::unix_time_ns();
    recorded.kind = hitch_msg_COMMAND_STOP;
    operator_io::sign_command(key_, recorded);
  } else {
    bool got = false;
    for (int i = 0; i < 200 && !got; ++i) {
      void* samples[1] = {&recorded};
      dds_sample_info_t info{};
      got = dds_take(recorder, samples, &info, 1, 1) == 1 && info.valid_data;
      if (!got) std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(got) << "the recorder saw no command";
  }
  ASSERT_EQ(dds_write(writer, &recorded), DDS_RETCODE_OK);
  std::string log;
  for (int i = 0; i < 200 && log.find("stale_sequence") == std::string::npos; ++i) {
    std::this_thread::sleep_for(10ms);
    log = log_text();
  }
  EXPECT_NE(log.find("\"reason\":\"stale_sequence\""), std::string::npos) << log;
  if (security_on()) {
    // The standby names the writer's certificate in the refusal too.
    EXPECT_NE(log.find("\"subject\":\"CN=test-operator,OU=operator,O=test-vehicle\""), std::string::npos) << log;
  }
}

TEST_F(OperatorCommandTest, ResumeAfterOperatorStopIsAcceptedOnlyWithLiveController) {
  ASSERT_EQ(send(hitch_msg_COMMAND_STOP, key_).result, CommandOutcome::Result::kAccepted);
  const CommandOutcome outcome = send(hitch_msg_COMMAND_RESUME, key_);
  EXPECT_EQ(outcome.result, CommandOutcome::Result::kRefused) << outcome.text;
  EXPECT_NE(outcome.text.find("controller not alive"), std::string::npos) << outcome.text;
}

}  // namespace
}  // namespace hitch::dds_test
