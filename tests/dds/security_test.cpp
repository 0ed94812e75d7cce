// DDS Security between real processes on loopback: identities and signed permissions made by
// hitch's own CA code, enforced by Cyclone's plugins (libdds_security_auth/_ac/_crypto).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

#include "framework/dds/security/vehicle_pki.hpp"
#include "tests/dds/secure_process.hpp"

namespace hitch::dds_test {
namespace {

using ::testing::HasSubstr;

class SecureDdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = "/tmp/hitch-secure-dds-" + std::to_string(::getpid());
    ::mkdir(root_.c_str(), 0700);
    std::string error;
    partition_ = "secure-" + std::to_string(::getpid());
    dds::security::InitOptions options;
    options.vehicle = "tractor-7";
    options.partition = partition_;
    ASSERT_TRUE(dds::security::init_vehicle(root_ + "/vehicle", options, error)) << error;
    options.vehicle = "stranger";  // another vehicle's CA: the same roles, the same topics
    ASSERT_TRUE(dds::security::init_vehicle(root_ + "/foreign", options, error)) << error;
  }
  static void TearDownTestSuite() { std::system(("rm -rf " + root_).c_str()); }

  void SetUp() override {
    domain_ = std::to_string(1 + (::getpid() + counter_++ * 7) % 200);
  }

  std::string identity(const std::string& vehicle, const std::string& role) { return root_ + "/" + vehicle + "/" + role; }

  // A node on this test's domain and partition; its output in a file of its own.
  std::unique_ptr<OutputProcess> node(const std::string& identity_dir, const std::string& mode, const std::string& topic,
                                      double seconds, const std::string& as_operator = "") {
    const std::string out = root_ + "/node-" + std::to_string(outputs_++) + ".out";
    std::vector<std::string> args{identity_dir, domain_, partition_, mode, topic, std::to_string(seconds), "50"};
    if (!as_operator.empty()) args.push_back(as_operator);
    return std::make_unique<OutputProcess>(HITCH_SECURE_NODE, args, out);
  }

  static long count_after(const std::string& output, const std::string& word) {
    const auto at = output.find(word + " ");
    return at == std::string::npos ? -1 : std::atol(output.c_str() + at + word.size() + 1);
  }

  static std::string root_;
  static int counter_;
  static int outputs_;
  static std::string partition_;
  std::string domain_;
};
std::string SecureDdsTest::partition_;
std::string SecureDdsTest::root_;
int SecureDdsTest::counter_ = 0;
int SecureDdsTest::outputs_ = 0;

TEST_F(SecureDdsTest, GraphsControlCommandReachesTheStandbyWhichIsGrantedToReadIt) {
  auto reader = node(identity("vehicle", "standby"), "read", "hitch_control_command", 4);
  auto writer = node(identity("vehicle", "graph"), "write", "hitch_control_command", 3);
  ASSERT_EQ(writer->wait(), 0) << writer->output();
  ASSERT_EQ(reader->wait(), 0) << reader->output();
  EXPECT_EQ(count_after(writer->output(), "matched"), 1) << writer->output();
  // 50 Hz for 3 s, minus the handshake and discovery.
  EXPECT_GT(count_after(reader->output(), "read"), 60) << reader->output();
}

TEST_F(SecureDdsTest, MonitorMayReadControlCommandButItsWriterIsRefused) {
  auto spoof = node(identity("vehicle", "monitor"), "write", "hitch_control_command", 1);
  EXPECT_EQ(spoof->wait(), 3);
  EXPECT_THAT(spoof->output(), HasSubstr("writer refused: DDS: create writer: Not Allowed By Security"));
  auto standby_writer = node(identity("vehicle", "standby"), "write", "hitch_operator_command", 1);
  EXPECT_EQ(standby_writer->wait(), 3) << "only operators write operator commands";
  auto reader = node(identity("vehicle", "monitor"), "read", "hitch_control_command", 4);
  auto writer = node(identity("vehicle", "graph"), "write", "hitch_control_command", 3);
  ASSERT_EQ(writer->wait(), 0) << writer->output();
  ASSERT_EQ(reader->wait(), 0) << reader->output();
  EXPECT_GT(count_after(reader->output(), "read"), 60) << reader->output();
}

TEST_F(SecureDdsTest, OnlyTheStandbyWritesItsStatusTopicAndOnlyTheGraphWritesTheGraphs) {
  // Neither is granted the other's topic at all: Cyclone refuses the topic before the writer.
  auto graph_as_standby = node(identity("vehicle", "graph"), "write", "hitch_standby_status", 1);
  EXPECT_EQ(graph_as_standby->wait(), 3);
  EXPECT_THAT(graph_as_standby->output(), HasSubstr("hitch_standby_status: Not Allowed By Security"));
  auto standby_as_graph = node(identity("vehicle", "standby"), "write", "hitch_supervisor_status", 1);
  EXPECT_EQ(standby_as_graph->wait(), 3);
  EXPECT_THAT(standby_as_graph->output(), HasSubstr("hitch_supervisor_status: Not Allowed By Security"));
  auto monitor_as_standby = node(identity("vehicle", "monitor"), "write", "hitch_standby_status", 1);
  EXPECT_EQ(monitor_as_standby->wait(), 3);

  // Each supervisor's own status reaches the monitor.
  auto standby_reader = node(identity("vehicle", "monitor"), "read", "hitch_standby_status", 4);
  auto graph_reader = node(identity("vehicle", "monitor"), "read", "hitch_supervisor_status", 4);
  auto standby = node(identity("vehicle", "standby"), "write", "hitch_standby_status", 3);
  auto graph = node(identity("vehicle", "graph"), "write", "hitch_supervisor_status", 3);
  ASSERT_EQ(standby->wait(), 0) << standby->output();
  ASSERT_EQ(graph->wait(), 0) << graph->output();
  ASSERT_EQ(standby_reader->wait(), 0) << standby_reader->output();
  ASSERT_EQ(graph_reader->wait(), 0) << graph_reader->output();
  EXPECT_GT(count_after(standby_reader->output(), "read"), 60) << standby_reader->output();
  EXPECT_GT(count_after(graph_reader->output(), "read"), 60) << graph_reader->output();
}

TEST_F(SecureDdsTest, ParticipantWithACertificateFromAnotherCaReadsNothingAndIsHeardByNoOne) {
  // Our graph writes; the stranger's monitor (its own CA) and a participant without security listen.
  auto foreign_reader = node(identity("foreign", "monitor"), "read", "hitch_control_command", 4);
  auto open_reader = node("-", "read", "hitch_control_command", 4);
  auto writer = node(identity("vehicle", "graph"), "write", "hitch_control_command", 3);
  ASSERT_EQ(writer->wait(), 0) << writer->output();
  ASSERT_EQ(foreign_reader->wait(), 0) << foreign_reader->output();
  ASSERT_EQ(open_reader->wait(), 0) << open_reader->output();
  EXPECT_EQ(count_after(writer->output(), "matched"), 0) << writer->output();
  EXPECT_EQ(count_after(foreign_reader->output(), "read"), 0);
  EXPECT_EQ(count_after(open_reader->output(), "read"), 0);

  // The stranger's graph (granted by its own CA) and an unsecured participant write; our standby hears none.
  auto reader = node(identity("vehicle", "standby"), "read", "hitch_control_command", 4);
  auto foreign_writer = node(identity("foreign", "graph"), "write", "hitch_control_command", 3);
  auto open_writer = node("-", "write", "hitch_control_command", 3);
  ASSERT_EQ(foreign_writer->wait(), 0) << foreign_writer->output();
  ASSERT_EQ(open_writer->wait(), 0) << open_writer->output();
  ASSERT_EQ(reader->wait(), 0) << reader->output();
  EXPECT_EQ(count_after(reader->output(), "read"), 0);
  EXPECT_EQ(count_after(foreign_writer->output(), "matched"), 0);
  EXPECT_EQ(count_after(open_writer->output(), "matched"), 0);
}

TEST_F(SecureDdsTest, ReaderLearnsTheOperatorFromTheWritersGrantedPartitionAndNoOneMayUseAnothersPartition) {
  std::string error;
  const std::time_t now = std::time(nullptr);
  ASSERT_TRUE(dds::security::add_operator(root_ + "/vehicle", "alice", now - 60, now + 3600, error)) << error;
  ASSERT_TRUE(dds::security::add_operator(root_ + "/vehicle", "bob", now - 60, now + 3600, error)) << error;
  const std::string alice = dds::security::operator_directory(root_ + "/vehicle", "alice");
  const std::string bob = dds::security::operator_directory(root_ + "/vehicle", "bob");
  auto impostor = node(bob, "write", "hitch_operator_command", 1, "alice");
  EXPECT_EQ(impostor->wait(), 3);
  EXPECT_THAT(impostor->output(), HasSubstr("Not Allowed By Security"));
  auto graph_as_operator = node(identity("vehicle", "graph"), "write", "hitch_operator_command", 1, "alice");
  EXPECT_EQ(graph_as_operator->wait(), 3);

  auto reader = node(identity("vehicle", "standby"), "read", "hitch_operator_command", 4);
  auto writer = node(alice, "write", "hitch_operator_command", 3, "alice");
  ASSERT_EQ(writer->wait(), 0) << writer->output();
  ASSERT_EQ(reader->wait(), 0) << reader->output();
  EXPECT_GT(count_after(reader->output(), "read"), 60) << reader->output();
  EXPECT_THAT(reader->output(), HasSubstr("operators alice,\n"));
}

TEST_F(SecureDdsTest, TamperedPermissionsOrAnotherKeyStopTheProcessAtStartNamingTheFile) {
  const std::string dir = root_ + "/tampered-graph";
  std::system(("rm -rf " + dir + " && cp -r " + identity("vehicle", "graph") + " " + dir).c_str());
  std::system(("sed -i 's/hitch_operator_command/hitch_operator_commanX/' " + dir + "/permissions.p7s").c_str());
  auto tampered = node(dir, "write", "hitch_control_command", 1);
  EXPECT_EQ(tampered->wait(), 2);
  EXPECT_THAT(tampered->output(), HasSubstr(dir + "/permissions.p7s: signature does not verify"));

  std::system(("cp " + identity("vehicle", "graph") + "/permissions.p7s " + dir + "/ && cp " + identity("vehicle", "monitor") +
               "/key.pem " + dir + "/key.pem")
                  .c_str());
  auto wrong_key = node(dir, "write", "hitch_control_command", 1);
  EXPECT_EQ(wrong_key->wait(), 2);
  EXPECT_THAT(wrong_key->output(), HasSubstr(dir + "/key.pem: private key does not match the certificate"));
}

}  // namespace
}  // namespace hitch::dds_test
