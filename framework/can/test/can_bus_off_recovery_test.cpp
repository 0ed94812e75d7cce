#include "framework/can/can_bus_off_recovery.hpp"

#include <linux/can/error.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/can/can_frame_compat.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::can {
namespace {
namespace bus_off_recovery {  // its own names in the unity build

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUs = 1'000;

// What a SocketCAN controller sends: the error frames of <linux/can/error.h>, through the
// same decoder the backends use.
can_frame error_frame(canid_t classes, std::uint8_t crtl = 0, std::uint8_t tx = 0, std::uint8_t rx = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  set_frame_length(f, CAN_ERR_DLC);
  f.data[1] = crtl;
  f.data[6] = tx;
  f.data[7] = rx;
  return f;
}
const can_frame kWarning = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_WARNING, 96, 0);
const can_frame kPassive = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 128, 0);
const can_frame kActive = error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
const can_frame kBusOff = error_frame(CAN_ERR_BUSOFF | CAN_ERR_CNT, 0, 255, 3);
const can_frame kRestarted = error_frame(CAN_ERR_RESTARTED);

struct Step {
  std::int64_t at_ns;
  const can_frame* report;  // null: only advance the clock
};

struct Expect {
  CanControllerState state;
  bool may_transmit;
  bool gave_up;
  std::uint64_t bus_offs;
  std::uint64_t restarts;
  std::uint64_t recoveries;
  std::int64_t outage_since_ns;
};

struct Case {
  std::string name;
  CanRecoveryConfig config;
  std::vector<Step> steps;
  Expect expect;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class RecoveryTableTest : public ::testing::TestWithParam<Case> {};

TEST_P(RecoveryTableTest, EndsInTheExpectedState) {
  const Case& c = GetParam();
  ASSERT_EQ(validate(c.config), "");
  CanBusOffRecovery recovery(c.config);
  for (const Step& step : c.steps) {
    if (step.report != nullptr) {
      recovery.on_report(decode_error_frame(*step.report), step.at_ns);
    } else {
      recovery.advance(step.at_ns);
    }
  }
  const CanRecoveryStatus& s = recovery.status();
  EXPECT_EQ(to_string(s.state), std::string(to_string(c.expect.state)));
  EXPECT_EQ(recovery.may_transmit(), c.expect.may_transmit);
  EXPECT_EQ(s.gave_up, c.expect.gave_up);
  EXPECT_EQ(s.bus_offs, c.expect.bus_offs);
  EXPECT_EQ(s.restarts, c.expect.restarts);
  EXPECT_EQ(s.recoveries, c.expect.recoveries);
  EXPECT_EQ(s.outage_since_ns, c.expect.outage_since_ns);
}

// 500 kbit/s (the DBC's rate): 128 x 11 bits = 2.816 ms; 250 kbit/s: 5.632 ms.
constexpr std::int64_t kWait500k = 2'816'000;
constexpr std::int64_t kWait250k = 5'632'000;

CanRecoveryConfig at(std::uint32_t bps, std::uint32_t restarts = 10, std::int64_t window_ns = 1'000 * kMs) {
  return CanRecoveryConfig{bps, restarts, window_ns};
}

std::vector<Step> flapping(int restarts, std::int64_t period_ns) {
  // A bus that fails every time: bus-off, restarted 20 ms later, bus-off again at once after
  // the recovery wait.
  std::vector<Step> steps;
  std::int64_t t = 0;
  for (int k = 0; k < restarts; ++k) {
    steps.push_back({t, &kBusOff});
    steps.push_back({t + 20 * kMs, &kRestarted});
    t += period_ns;
  }
  steps.push_back({t, &kBusOff});
  return steps;
}

INSTANTIATE_TEST_SUITE_P(
    Table, RecoveryTableTest,
    ::testing::Values(
        Case{"StartsErrorActive", at(500'000), {}, {CanControllerState::kErrorActive, true, false, 0, 0, 0, -1}},
        Case{"WarningIsStillErrorActive", at(500'000), {{1 * kMs, &kWarning}},
             {CanControllerState::kErrorActive, true, false, 0, 0, 0, -1}},
        Case{"PassiveStillTransmits", at(500'000), {{1 * kMs, &kWarning}, {2 * kMs, &kPassive}},
             {CanControllerState::kErrorPassive, true, false, 0, 0, 0, -1}},
        Case{"PassiveBackToActive", at(500'000), {{2 * kMs, &kPassive}, {9 * kMs, &kActive}},
             {CanControllerState::kErrorActive, true, false, 0, 0, 0, -1}},
        Case{"BusOffStopsTransmitting", at(500'000), {{2 * kMs, &kPassive}, {3 * kMs, &kBusOff}, {50 * kMs, nullptr}},
             {CanControllerState::kBusOff, false, false, 1, 0, 0, 3 * kMs}},
        Case{"RestartStartsTheRecoveryWait", at(500'000), {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}},
             {CanControllerState::kRecovering, false, false, 1, 1, 0, 3 * kMs}},
        Case{"OneNanosecondBeforeTheIsoWaitStillRecovering", at(500'000),
             {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}, {23 * kMs + kWait500k - 1, nullptr}},
             {CanControllerState::kRecovering, false, false, 1, 1, 0, 3 * kMs}},
        Case{"After128x11BitsAt500kErrorActive", at(500'000),
             {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}, {23 * kMs + kWait500k, nullptr}},
             {CanControllerState::kErrorActive, true, false, 1, 1, 1, -1}},
        Case{"At250kTheWaitIs5_632ms", at(250'000),
             {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}, {23 * kMs + kWait500k, nullptr}},
             {CanControllerState::kRecovering, false, false, 1, 1, 0, 3 * kMs}},
        Case{"At250kActiveAfter5_632ms", at(250'000),
             {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}, {23 * kMs + kWait250k, nullptr}},
             {CanControllerState::kErrorActive, true, false, 1, 1, 1, -1}},
        Case{"ControllerThatLeavesBusOffByItselfRecoversToo", at(500'000),
             {{3 * kMs, &kBusOff}, {10 * kMs, &kActive}, {10 * kMs + kWait500k, nullptr}},
             {CanControllerState::kErrorActive, true, false, 1, 1, 1, -1}},
        Case{"BusOffDuringTheWaitIsAFailedRetryOfTheSameOutage", at(500'000),
             {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}, {24 * kMs, &kBusOff}},
             {CanControllerState::kBusOff, false, false, 2, 1, 0, 3 * kMs}},
        Case{"PassiveReportDuringTheWaitDoesNotEndIt", at(500'000),
             {{3 * kMs, &kBusOff}, {23 * kMs, &kRestarted}, {24 * kMs, &kPassive}},
             {CanControllerState::kRecovering, false, false, 1, 1, 0, 3 * kMs}},
        Case{"RestartWhileActiveIsNoRestart", at(500'000), {{3 * kMs, &kRestarted}},
             {CanControllerState::kErrorActive, true, false, 0, 0, 0, -1}},
        // Budget 3 per second, a retry every 30 ms: three restarts spent, the fourth bus-off gives up.
        Case{"BudgetSpentGivesUp", at(500'000, 3), flapping(3, 30 * kMs),
             {CanControllerState::kBusOff, false, true, 4, 3, 3, 90 * kMs}},
        Case{"WithinTheBudgetKeepsRetrying", at(500'000, 4), flapping(3, 30 * kMs),
             {CanControllerState::kBusOff, false, false, 4, 3, 3, 90 * kMs}},
        // Restarts 400 ms apart with a 1 s window: the first has left it by the fourth bus-off.
        Case{"RestartsOutsideTheWindowDoNotCount", at(500'000, 3), flapping(3, 400 * kMs),
             {CanControllerState::kBusOff, false, false, 4, 3, 3, 1200 * kMs}},
        // Given up, restarted by the kernel, recovered: silent until the window holds no restart.
        Case{"GivenUpStaysSilentWhileTheWindowHoldsARestart", at(500'000, 1),
             {{0, &kBusOff}, {20 * kMs, &kRestarted}, {30 * kMs, &kBusOff}, {50 * kMs, &kRestarted},
              {1000 * kMs, nullptr}},
             {CanControllerState::kErrorActive, false, true, 2, 2, 2, -1}},
        Case{"GivenUpLiftsOnceTheWindowIsClear", at(500'000, 1),
             {{0, &kBusOff}, {20 * kMs, &kRestarted}, {30 * kMs, &kBusOff}, {50 * kMs, &kRestarted},
              {1050 * kMs, nullptr}},
             {CanControllerState::kErrorActive, true, false, 2, 2, 2, -1}}),
    [](const ::testing::TestParamInfo<Case>& param) { return param.param.name; });

TEST(CanBusOffRecoveryTest, IsoWaitIs128Times11BitTimes) {
  EXPECT_EQ(iso_recovery_ns(250'000), kWait250k);
  EXPECT_EQ(iso_recovery_ns(500'000), kWait500k);
  EXPECT_EQ(iso_recovery_ns(1'000'000), 1'408 * kUs);
  EXPECT_EQ(iso_recovery_ns(125'000), 11'264 * kUs);
}

TEST(CanBusOffRecoveryTest, CountersComeFromTheReportAndResetAtRestart) {
  CanBusOffRecovery recovery(at(500'000));
  recovery.on_report(decode_error_frame(kPassive), 1 * kMs);
  EXPECT_EQ(recovery.status().tx_error_count, 128);
  recovery.on_report(decode_error_frame(kBusOff), 2 * kMs);
  EXPECT_EQ(recovery.status().tx_error_count, 255);
  EXPECT_EQ(recovery.status().rx_error_count, 3);
  recovery.on_report(decode_error_frame(kRestarted), 22 * kMs);
  EXPECT_EQ(recovery.status().tx_error_count, 0);
  EXPECT_EQ(recovery.status().rx_error_count, 0);
  EXPECT_EQ(recovery.status().recovery_done_ns, 22 * kMs + kWait500k);
  EXPECT_EQ(recovery.status().restarts_in_window, 1u);
}

TEST(CanBusOffRecoveryTest, WindowCountDrains) {
  CanBusOffRecovery recovery(at(500'000, 10, 100 * kMs));
  for (int k = 0; k < 3; ++k) {
    recovery.on_report(decode_error_frame(kBusOff), k * 10 * kMs);
    recovery.on_report(decode_error_frame(kRestarted), k * 10 * kMs + 5 * kMs);
  }
  EXPECT_EQ(recovery.status().restarts_in_window, 3u);
  recovery.advance(105 * kMs);  // the restart at 5 ms is 100 ms old: out
  EXPECT_EQ(recovery.status().restarts_in_window, 2u);
  recovery.advance(125 * kMs);
  EXPECT_EQ(recovery.status().restarts_in_window, 0u);
}

TEST(CanBusOffRecoveryTest, MoreRestartsThanTheRingStillCountTheBudgetRight) {
  CanBusOffRecovery recovery(at(500'000, kMaxRestartBudget, 10'000 * kMs));
  for (std::uint32_t k = 0; k < kMaxRestartBudget; ++k) {
    recovery.on_report(decode_error_frame(kBusOff), k * 10 * kMs);
    EXPECT_FALSE(recovery.status().gave_up) << k;
    recovery.on_report(decode_error_frame(kRestarted), k * 10 * kMs + 5 * kMs);
  }
  recovery.on_report(decode_error_frame(kBusOff), 400 * kMs);
  EXPECT_TRUE(recovery.status().gave_up);
  EXPECT_EQ(recovery.status().give_ups, 1u);
}

TEST(CanBusOffRecoveryTest, ConfigIsValidated) {
  EXPECT_EQ(validate(CanRecoveryConfig{}), "");
  EXPECT_EQ(validate(at(5'000)), "bit_rate_bps must be 10000..1000000");
  EXPECT_EQ(validate(at(2'000'000)), "bit_rate_bps must be 10000..1000000");
  EXPECT_EQ(validate(at(500'000, 0)), "max_restarts must be 1..32");
  EXPECT_EQ(validate(at(500'000, 33)), "max_restarts must be 1..32");
  EXPECT_EQ(validate(at(500'000, 10, 0)), "window must be positive");
}

TEST(CanBusOffRecoveryTest, NeverAllocates) {
  CanBusOffRecovery recovery(at(500'000, 3));
  const CanErrorReport off = decode_error_frame(kBusOff);
  const CanErrorReport restarted = decode_error_frame(kRestarted);
  hitch::testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    recovery.on_report(off, k * 30 * kMs);
    recovery.on_report(restarted, k * 30 * kMs + 20 * kMs);
    recovery.advance(k * 30 * kMs + 25 * kMs);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(recovery.status().gave_up);
}

}  // namespace bus_off_recovery
}  // namespace
}  // namespace hitch::can
