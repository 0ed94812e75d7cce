#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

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
  EXPECT_STREQ(injected_kind(Fault::kCanMessageLost), "can_loss");
}

TEST(SupervisorFaultTest, InjectedKindsAreTheHilSpecsFaultKinds) {
  // hil-interface.md, scenario `faults[].kind`.
  const std::set<std::string> kinds{"gps_dropout", "gps_degraded", "gps_jump", "solver_overrun",
                                    "can_loss", "can_corrupt", "can_bus_off", "sensor_stuck",
                                    "sensor_noise", "nan", "actuator_stuck", "component_crash"};
  std::set<std::string> covered;
  for (int i = 0; i < kFaultCount; ++i) {
    const std::string kind = injected_kind(static_cast<Fault>(i));
    if (kind.empty()) continue;
    EXPECT_EQ(kinds.count(kind), 1u) << kind;
    covered.insert(kind);
  }
  // Every injectable kind but sensor_noise (reported only through its effect on the estimate).
  EXPECT_EQ(covered.size(), kinds.size() - 1);
  EXPECT_EQ(covered.count("sensor_noise"), 0u);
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
