#include "framework/dds/dds_settings.hpp"

#include <gtest/gtest.h>

#include "framework/dds/participant.hpp"

namespace hitch::dds {
namespace {

constexpr const char* kSettings = R"(
domain_id: 7
partition: field-3
qos:
  command: {reliability: reliable, depth: 1, deadline_s: 0.3, liveliness: automatic, lease_s: 0.3}
  telemetry: {reliability: best_effort, lifespan_s: 1}
publish:
  - {port: controller.command, topic: hitch_control_command, qos: command}
subscribe:
  - {port: monitor.state, topic: hitch_vehicle_state, qos: telemetry}
)";

TEST(DdsSettingsTest, ReadsDomainPartitionProfilesAndBindings) {
  std::string error;
  const auto settings = parse_dds_settings(YAML::Load(kSettings), error);
  ASSERT_TRUE(settings) << error;
  EXPECT_EQ(settings->domain_id, 7u);
  EXPECT_EQ(settings->partition, "field-3");
  const PortBinding* command = settings->find_publish("controller.command");
  ASSERT_NE(command, nullptr);
  EXPECT_EQ(command->topic, "hitch_control_command");
  EXPECT_DOUBLE_EQ(settings->profile(*command).deadline_s, 0.3);
  const PortBinding* state = settings->find_subscribe("monitor.state");
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(settings->profile(*state).reliability, Reliability::best_effort);
  EXPECT_EQ(settings->find_publish("monitor.state"), nullptr);
}

TEST(DdsSettingsTest, SecurityDirNamesTheVehiclesIdentitiesAndEachRoleFindsItsOwn) {
  std::string error;
  const auto settings = parse_dds_settings(YAML::Load("{security_dir: /etc/hitch/security}"), error);
  ASSERT_TRUE(settings) << error;
  EXPECT_EQ(settings->security_dir, "/etc/hitch/security");
  EXPECT_EQ(identity_directory(*settings, "graph"), "/etc/hitch/security/graph");
  EXPECT_EQ(identity_directory(*settings, "operator-alice"), "/etc/hitch/security/operator-alice");
  EXPECT_FALSE(parse_dds_settings(YAML::Load("{security_dir: ''}"), error));
  EXPECT_EQ(error, "dds.security_dir: must not be empty (leave the key out to run without DDS Security)");
}

TEST(DdsSettingsTest, RejectsBindingToMissingProfile) {
  std::string error;
  EXPECT_FALSE(parse_dds_settings(YAML::Load("{publish: [{port: a.b, topic: t, qos: nope}]}"), error));
  EXPECT_EQ(error, "dds.publish[0].qos: no profile named 'nope'");
}

TEST(DdsSettingsTest, RejectsPortBoundTwice) {
  std::string error;
  EXPECT_FALSE(parse_dds_settings(
      YAML::Load("{qos: {q: {}}, publish: [{port: a.b, topic: t, qos: q}, {port: a.b, topic: u, qos: q}]}"), error));
  EXPECT_EQ(error, "dds.publish[1].port: 'a.b' is bound twice");
}

TEST(DdsSettingsTest, RejectsDomainOutOfRange) {
  std::string error;
  EXPECT_FALSE(parse_dds_settings(YAML::Load("{domain_id: 231}"), error));
  EXPECT_EQ(error, "dds.domain_id: must be an integer in [0, 230]");
}

TEST(DdsSettingsTest, RejectsUnknownKey) {
  std::string error;
  EXPECT_FALSE(parse_dds_settings(YAML::Load("{domain: 1}"), error));
  EXPECT_EQ(error, "dds.domain: unknown key");
}

}  // namespace
}  // namespace hitch::dds
