#include "framework/can/recovering_can_transport.hpp"

#include <gtest/gtest.h>

#include <deque>

#include "tests/support/allocation_counter.hpp"

namespace hitch::can {
namespace {
namespace recovering_transport {  // its own names in the unity build

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kWait500k = 2'816'000;

// A backend whose receive queue the test fills and whose sends it counts.
class ScriptedTransport final : public CanTransport {
 public:
  CanIoStatus send(const can_frame&) noexcept override {
    ++sent;
    return CanIoStatus::kOk;
  }
  CanIoStatus receive(CanReceived& out) noexcept override {
    if (queue.empty()) return CanIoStatus::kWouldBlock;
    out = queue.front();
    queue.pop_front();
    if (!is_error_frame(out.frame)) return CanIoStatus::kOk;
    out.error = decode_error_frame(out.frame);
    state = next_bus_state(state, out.error);
    return CanIoStatus::kBusError;
  }
  CanBusState bus_state() const noexcept override { return state; }
  void push(const can_frame& frame, std::int64_t at_ns) { queue.push_back(CanReceived{frame, at_ns, {}}); }

  std::deque<CanReceived> queue;
  CanBusState state = CanBusState::kErrorActive;
  int sent = 0;
};

can_frame data_frame() {
  can_frame f{};
  f.can_id = 0x100;
  f.len = 2;
  return f;
}

void drain(CanTransport& t) {
  CanReceived got;
  while (t.receive(got) != CanIoStatus::kWouldBlock) {
  }
}

TEST(RecoveringCanTransportTest, RefusesSendsFromBusOffUntilTheIsoWaitAfterTheRestart) {
  ScriptedTransport inner;
  RecoveringCanTransport driver(inner, CanRecoveryConfig{500'000, 10, 1'000 * kMs});
  driver.on_tick(0);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kOk);
  inner.push(make_bus_off_error_frame(), 5 * kMs);
  driver.on_tick(6 * kMs);
  drain(driver);
  EXPECT_EQ(driver.bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kBusOff);
  inner.push(make_restarted_error_frame(), 25 * kMs);
  driver.on_tick(26 * kMs);
  drain(driver);
  // The backend says error-active; the controller is still in its recovery wait.
  EXPECT_EQ(inner.bus_state(), CanBusState::kErrorActive);
  EXPECT_EQ(driver.bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(driver.link_status().recovery.state, CanControllerState::kRecovering);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kBusOff);
  driver.on_tick(25 * kMs + kWait500k - 1);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kBusOff);
  driver.on_tick(25 * kMs + kWait500k);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kOk);
  EXPECT_EQ(driver.bus_state(), CanBusState::kErrorActive);
  EXPECT_EQ(inner.sent, 2);
  EXPECT_EQ(driver.counts().refused_recovering, 3u);
  const CanLinkStatus status = driver.link_status();
  EXPECT_TRUE(status.has_recovery);
  EXPECT_EQ(status.recovery.bus_offs, 1u);
  EXPECT_EQ(status.recovery.restarts, 1u);
  EXPECT_EQ(status.recovery.recoveries, 1u);
  EXPECT_EQ(status.refused_send_streak, 0u);
}

TEST(RecoveringCanTransportTest, ReceiveStampsAdvanceTheClock) {
  ScriptedTransport inner;
  RecoveringCanTransport driver(inner, CanRecoveryConfig{500'000, 10, 1'000 * kMs});
  inner.push(make_bus_off_error_frame(), 5 * kMs);
  inner.push(make_restarted_error_frame(), 25 * kMs);
  inner.push(data_frame(), 25 * kMs + kWait500k);  // another node's frame, after the wait
  drain(driver);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kOk);
}

TEST(RecoveringCanTransportTest, RefusedSendsAreAStreakOnTheLinkStatus) {
  ScriptedTransport inner;
  RecoveringCanTransport driver(inner, CanRecoveryConfig{});
  inner.push(make_bus_off_error_frame(), 5 * kMs);
  drain(driver);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kBusOff);
  EXPECT_EQ(driver.link_status().refused_send_streak, 4u);
  EXPECT_EQ(inner.sent, 0);
}

TEST(RecoveringCanTransportTest, BackendThatLeavesBusOffSilentlyIsARestart) {
  // SocketCAN's probe: carrier back after a down/up, no restart frame.
  ScriptedTransport inner;
  RecoveringCanTransport driver(inner, CanRecoveryConfig{});
  inner.push(make_bus_off_error_frame(), 5 * kMs);
  drain(driver);
  inner.state = CanBusState::kErrorActive;
  driver.on_tick(1'005 * kMs);
  EXPECT_EQ(driver.link_status().recovery.state, CanControllerState::kRecovering);
  EXPECT_EQ(driver.link_status().recovery.recovery_done_ns, 1'005 * kMs + kWait500k);
}

TEST(RecoveringCanTransportTest, SpentBudgetKeepsTheDriverSilentAndSaysSo) {
  ScriptedTransport inner;
  RecoveringCanTransport driver(inner, CanRecoveryConfig{500'000, 2, 1'000 * kMs});
  for (int k = 0; k < 3; ++k) {
    inner.push(make_bus_off_error_frame(), k * 30 * kMs);
    inner.push(make_restarted_error_frame(), k * 30 * kMs + 20 * kMs);
  }
  drain(driver);
  driver.on_tick(100 * kMs);
  const CanLinkStatus status = driver.link_status();
  EXPECT_TRUE(status.recovery.gave_up);
  EXPECT_EQ(status.recovery.state, CanControllerState::kErrorActive);
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kBusOff);
  EXPECT_EQ(driver.counts().refused_given_up, 1u);
  driver.on_tick(1'100 * kMs);  // the window holds no restart: the driver sends again
  EXPECT_EQ(driver.send(data_frame()), CanIoStatus::kOk);
}

TEST(RecoveringCanTransportTest, NeverAllocatesOnItsPath) {
  ScriptedTransport inner;
  RecoveringCanTransport driver(inner, CanRecoveryConfig{});
  const can_frame frame = data_frame();
  hitch::testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    driver.on_tick(k * kMs);
    (void)driver.send(frame);
    (void)driver.link_status();
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace recovering_transport
}  // namespace
}  // namespace hitch::can
