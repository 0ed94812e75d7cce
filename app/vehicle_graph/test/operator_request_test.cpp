// What each accepted operator command asks of the supervisor.
#include "app/vehicle_graph/operator_request.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace hitch::vehicle_graph {
namespace {

hitch_msg_OperatorCommand command(hitch_msg_OperatorCommandKind kind, const char* mode = "") {
  hitch_msg_OperatorCommand c{};
  c.kind = kind;
  std::strncpy(c.mode, mode, sizeof(c.mode) - 1);
  return c;
}

TEST(OperatorRequestTest, EngageResumeAcknowledgeAndStopSetTheirFlagOnly) {
  supervisor::OperatorInput in;
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_ENGAGE), in), "");
  EXPECT_TRUE(in.engage);
  EXPECT_FALSE(in.resume || in.acknowledge || in.stop);
  EXPECT_EQ(in.nominal_mode, supervisor::Mode::kIdle);  // kIdle: the supervisor keeps its nominal mode
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_RESUME), in), "");
  EXPECT_TRUE(in.resume);
  EXPECT_FALSE(in.engage || in.acknowledge || in.stop);
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_ACKNOWLEDGE), in), "");
  EXPECT_TRUE(in.acknowledge);
  EXPECT_FALSE(in.engage || in.resume || in.stop);
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_STOP), in), "");
  EXPECT_TRUE(in.stop);
  EXPECT_FALSE(in.engage || in.resume || in.acknowledge);
  EXPECT_FALSE(in.path_complete);
}

TEST(OperatorRequestTest, ModeSetsTheNominalModeForEachTrackingMode) {
  supervisor::OperatorInput in;
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_REQUEST_MODE, "DECENTRALIZED"), in), "");
  EXPECT_EQ(in.nominal_mode, supervisor::Mode::kDecentralized);
  EXPECT_FALSE(in.engage || in.resume || in.acknowledge || in.stop);
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_REQUEST_MODE, "CENTRALIZED"), in), "");
  EXPECT_EQ(in.nominal_mode, supervisor::Mode::kCentralized);
  ASSERT_STREQ(operator_request(command(hitch_msg_COMMAND_REQUEST_MODE, "COOPERATIVE"), in), "");
  EXPECT_EQ(in.nominal_mode, supervisor::Mode::kCooperative);
}

TEST(OperatorRequestTest, RefusesModesTheSupervisorEntersItselfAndUnknownKinds) {
  supervisor::OperatorInput in;
  for (const char* mode : {"IDLE", "SAFE_STOP", "STOPPED", "decentralized", ""}) {
    const std::string why = operator_request(command(hitch_msg_COMMAND_REQUEST_MODE, mode), in);
    EXPECT_NE(why.find("not a mode the operator may choose"), std::string::npos) << mode;
    EXPECT_EQ(in.nominal_mode, supervisor::Mode::kIdle) << mode;
  }
  hitch_msg_OperatorCommand bad = command(hitch_msg_COMMAND_STOP);
  const std::uint32_t out_of_range = 77;
  std::memcpy(&bad.kind, &out_of_range, sizeof out_of_range);
  EXPECT_STREQ(operator_request(bad, in), "unknown command");
  EXPECT_FALSE(in.stop);
}

}  // namespace
}  // namespace hitch::vehicle_graph
