#include <gtest/gtest.h>

#include <cstring>

#include "supervisor/supervisor.hpp"

namespace hitch::supervisor {
namespace {

TEST(SupervisorModeTest, NamesAreTheSpecsAndOrderIsSeverity) {
  EXPECT_STREQ(to_string(Mode::kCooperative), "COOPERATIVE");
  EXPECT_STREQ(to_string(Mode::kSafeStop), "SAFE_STOP");
  EXPECT_EQ(most_severe(Mode::kDecentralized, Mode::kSafeStop), Mode::kSafeStop);
  EXPECT_EQ(most_severe(Mode::kStopped, Mode::kCooperative), Mode::kStopped);
}

TEST(SupervisorFaultTest, EveryFaultHasANameAndAMonitorAndParsesBack) {
  for (int i = 0; i < kFaultCount; ++i) {
    const auto fault = static_cast<Fault>(i);
    Fault parsed{};
    ASSERT_TRUE(parse_fault(to_string(fault), parsed)) << i;
    EXPECT_EQ(parsed, fault);
    EXPECT_GT(std::strlen(monitor_name(fault)), 0u);
  }
}

TEST(SupervisorFaultTest, ActionsParseByTheirSchemaNames) {
  for (const char* name : {"report", "decentralized", "escalate", "safe_stop", "stop"}) {
    FaultAction action{};
    ASSERT_TRUE(parse_fault_action(name, action)) << name;
    EXPECT_STREQ(to_string(action), name);
  }
  FaultAction action{};
  EXPECT_FALSE(parse_fault_action("panic", action));
}

}  // namespace
}  // namespace hitch::supervisor
