#include "framework/dds/security_refusals.hpp"

#include <gtest/gtest.h>

#include "framework/dds/writer_identity.hpp"

namespace hitch::dds {
namespace {

TEST(SecurityRefusalsTest, HandshakeRefusalInCyclonesLogNamesTheSubjectAsThePermissionsDo) {
  // The line Cyclone 0.10.2's auth plugin logs for a revoked certificate (seen on this machine).
  SecurityRefusal refusal;
  ASSERT_TRUE(SecurityRefusals::parse(
      "fsm: Begin handshake reply failed: Certificate not valid: error: certificate revoked; subject: "
      "/O=tractor-7/OU=operator/CN=carol(code: 200)",
      refusal));
  EXPECT_EQ(refusal.subject, "CN=carol,OU=operator,O=tractor-7");
  EXPECT_EQ(refusal.reason, "certificate revoked");
  EXPECT_FALSE(SecurityRefusals::parse("fsm: handshake_debug (lguid=1:2:3:4 rguid=5:6:7:8) act=x", refusal));
  EXPECT_FALSE(SecurityRefusals::parse("some other warning: error: x; subject: /CN=y", refusal));
}

TEST(WriterIdentityTest, OperatorPartitionAndSubjectFollowTheVehiclesNaming) {
  EXPECT_EQ(operator_partition("hitch", "alice"), "hitch.operator.alice");
  EXPECT_EQ(operator_subject("alice", "CN=standby,OU=process,O=tractor-7"), "CN=alice,OU=operator,O=tractor-7");
}

}  // namespace
}  // namespace hitch::dds
