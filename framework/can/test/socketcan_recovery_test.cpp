// SocketCanTransport's state logic against a scripted kernel (scripted_can_socket_calls.hpp):
// what a vehicle's bus does that vcan never does.
#include <linux/can/raw.h>
#include <net/if.h>

#include <gtest/gtest.h>

#include "framework/can/can_frame_compat.hpp"
#include "framework/can/socketcan_transport.hpp"
#include "framework/can/test/scripted_can_socket_calls.hpp"

namespace hitch::can {
namespace {

constexpr std::int64_t kThirtyDaysNs = 30LL * 24 * 3600 * 1'000'000'000;

can_frame command(std::uint8_t counter) {
  can_frame frame{};
  frame.can_id = 0x100;
  set_frame_length(frame, 4);
  frame.data[0] = counter;
  return frame;
}

can_frame crtl(std::uint8_t bits) {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT;
  set_frame_length(frame, CAN_ERR_DLC);
  frame.data[1] = bits;
  return frame;
}

class SocketCanRecoveryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    kernel_.monotonic = kThirtyDaysNs;
    SocketCanConfig config{"can0", {0x110, 0x111, 0x120}, true};
    auto opened = SocketCanTransport::open(config, kernel_);
    ASSERT_NE(opened.transport, nullptr) << opened.error;
    can_ = std::move(opened.transport);
  }

  void deliver(const can_frame& frame, CanReceiveMeta meta = {}) {
    test::ScriptedCanSocketCalls::Received r;
    r.frame = frame;
    r.meta = meta;
    kernel_.inbox.push_back(r);
  }
  void deliver_error(int error) {
    test::ScriptedCanSocketCalls::Received r;
    r.result = -error;
    kernel_.inbox.push_back(r);
  }
  CanIoStatus receive() { return can_->receive(received_); }

  test::ScriptedCanSocketCalls kernel_;
  std::unique_ptr<SocketCanTransport> can_;
  CanReceived received_;
};

TEST_F(SocketCanRecoveryTest, KernelFiltersAreTheConfiguredIdsWithOverflowCountingOn) {
  ASSERT_EQ(kernel_.filters.size(), 3u);
  EXPECT_EQ(kernel_.filters[1].can_id, 0x111u);
  EXPECT_EQ(kernel_.filters[1].can_mask, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_TRUE(kernel_.has_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER));
  EXPECT_TRUE(kernel_.has_option(SOL_SOCKET, SO_RXQ_OVFL));
  EXPECT_TRUE(kernel_.has_option(SOL_SOCKET, SO_TIMESTAMPNS));
  EXPECT_EQ(kernel_.bound_indices, std::vector<int>{7});
}

TEST_F(SocketCanRecoveryTest, WarningPassiveBusOffRestartedFollowTheErrorFrames) {
  deliver(crtl(CAN_ERR_CRTL_TX_WARNING));
  deliver(crtl(CAN_ERR_CRTL_TX_PASSIVE));
  deliver(make_bus_off_error_frame());
  deliver(make_restarted_error_frame());
  const CanBusState expected[] = {CanBusState::kErrorWarning, CanBusState::kErrorPassive, CanBusState::kBusOff,
                                  CanBusState::kErrorActive};
  for (const CanBusState state : expected) {
    ASSERT_EQ(receive(), CanIoStatus::kBusError);
    EXPECT_EQ(can_->bus_state(), state);
  }
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kOk);
}

// restart-ms 0, or `ip link set can0 down/up`: the kernel sends no RESTARTED frame.
TEST_F(SocketCanRecoveryTest, BusOffWithoutARestartFrameEndsWhenTheCarrierIsBack) {
  deliver(make_bus_off_error_frame());
  kernel_.flags = IFF_UP;  // can_bus_off(): carrier off
  ASSERT_EQ(receive(), CanIoStatus::kBusError);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kBusOff);
  kernel_.advance_ms(60);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kBusOff);
  kernel_.flags = IFF_UP | IFF_RUNNING;  // restarted by the kernel's timer or by hand
  EXPECT_EQ(can_->send(command(1)), CanIoStatus::kBusOff);  // not probed again yet
  kernel_.advance_ms(50);
  EXPECT_EQ(can_->send(command(2)), CanIoStatus::kOk);
  EXPECT_EQ(can_->bus_state(), CanBusState::kErrorActive);
  EXPECT_EQ(can_->counts().recoveries_seen_by_probe, 1u);
  ASSERT_EQ(kernel_.on_the_bus.size(), 1u);
  EXPECT_EQ(kernel_.on_the_bus[0].data[0], 2);
}

TEST_F(SocketCanRecoveryTest, BusOffThatNothingRestartsIsRestartedByDownAndUp) {
  deliver(make_bus_off_error_frame());
  kernel_.flags = IFF_UP;
  ASSERT_EQ(receive(), CanIoStatus::kBusError);
  for (int ms = 0; ms < 950; ms += 50) {
    kernel_.advance_ms(50);
    EXPECT_EQ(can_->send(command(0)), CanIoStatus::kBusOff) << ms;
  }
  EXPECT_TRUE(kernel_.flag_writes.empty());
  kernel_.advance_ms(100);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kBusOff);
  ASSERT_EQ(kernel_.flag_writes.size(), 2u);
  EXPECT_EQ(kernel_.flag_writes[0] & IFF_UP, 0u);
  EXPECT_NE(kernel_.flag_writes[1] & IFF_UP, 0u);
  EXPECT_EQ(can_->counts().restarts, 1u);
  EXPECT_EQ(can_->send(command(1)), CanIoStatus::kOk);  // probed at once after the restart
}

TEST_F(SocketCanRecoveryTest, RestartRefusedWithoutCapNetAdminIsCountedAndStaysBusOff) {
  kernel_.set_flags_error = -EPERM;
  deliver(make_bus_off_error_frame());
  kernel_.flags = IFF_UP;
  ASSERT_EQ(receive(), CanIoStatus::kBusError);
  kernel_.advance_ms(1100);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kBusOff);
  EXPECT_EQ(can_->counts().interface_control_failures, 1u);
  EXPECT_EQ(can_->last_errno(), EPERM);
  EXPECT_EQ(can_->bus_state(), CanBusState::kBusOff);
}

TEST_F(SocketCanRecoveryTest, EnetdownIsTheLinkDownNotBusOff) {
  kernel_.flags = 0;  // ip link set can0 down
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kLinkDown);
  EXPECT_EQ(can_->bus_state(), CanBusState::kErrorActive);
  EXPECT_FALSE(can_->link_status().link_up);
  EXPECT_EQ(can_->link(), SocketCanLink::kDown);
  kernel_.advance_ms(10);
  EXPECT_EQ(can_->send(command(1)), CanIoStatus::kLinkDown);
  kernel_.flags = IFF_UP | IFF_RUNNING;
  kernel_.advance_ms(50);
  EXPECT_EQ(can_->send(command(2)), CanIoStatus::kOk);
  EXPECT_TRUE(can_->link_status().link_up);
  EXPECT_EQ(can_->counts().link_down_events, 1u);
}

TEST_F(SocketCanRecoveryTest, ReceivedEnetdownMarksTheLinkDown) {
  deliver_error(ENETDOWN);
  kernel_.flags = 0;
  EXPECT_EQ(receive(), CanIoStatus::kLinkDown);
  EXPECT_FALSE(can_->link_status().link_up);
  EXPECT_EQ(can_->bus_state(), CanBusState::kErrorActive);
}

TEST_F(SocketCanRecoveryTest, UnpluggedAdapterIsReopenedWhenItIsReplugged) {
  kernel_.unplug();
  deliver_error(ENODEV);  // raw_notify(NETDEV_UNREGISTER) sets sk_err
  EXPECT_EQ(receive(), CanIoStatus::kLinkDown);
  EXPECT_EQ(can_->link(), SocketCanLink::kGone);
  EXPECT_EQ(kernel_.open_sockets, 0);
  EXPECT_EQ(can_->fd(), -1);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kLinkDown);
  kernel_.advance_ms(500);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kLinkDown);
  EXPECT_EQ(can_->counts().reopen_failures, 1u);
  kernel_.replug(12);  // a USB adapter comes back with another index
  kernel_.advance_ms(499);
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kLinkDown);
  kernel_.advance_ms(1);
  EXPECT_EQ(can_->send(command(3)), CanIoStatus::kOk);
  EXPECT_EQ(kernel_.bound_indices.back(), 12);
  EXPECT_EQ(kernel_.filters.size(), 3u);  // the filters are set on the new socket too
  EXPECT_EQ(kernel_.open_sockets, 1);
  EXPECT_EQ(can_->counts().reopens, 1u);
  EXPECT_TRUE(can_->link_status().link_up);
}

TEST_F(SocketCanRecoveryTest, EnxioOnSendAfterUnplugClosesAndReopens) {
  kernel_.unplug();
  EXPECT_EQ(can_->send(command(0)), CanIoStatus::kLinkDown);
  EXPECT_EQ(can_->link(), SocketCanLink::kGone);
  EXPECT_EQ(can_->last_errno(), ENXIO);
  kernel_.replug(7);
  kernel_.advance_ms(500);
  EXPECT_EQ(can_->send(command(1)), CanIoStatus::kOk);
}

// A cut cable at the controller: no ACK, the node goes error-passive (never bus-off), the
// queue fills and every send is refused.
TEST_F(SocketCanRecoveryTest, RefusedSendStreakIsReportedAndEndsWithTheNextSend) {
  kernel_.acknowledged = false;
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_EQ(can_->send(command(i)), CanIoStatus::kOk);  // queued
  for (int i = 0; i < 5; ++i) EXPECT_EQ(can_->send(command(10)), CanIoStatus::kWouldBlock);
  EXPECT_EQ(can_->link_status().refused_send_streak, 5u);
  EXPECT_EQ(can_->last_errno(), ENOBUFS);
  EXPECT_EQ(can_->bus_state(), CanBusState::kErrorActive);
  kernel_.restore_acknowledgement();
  EXPECT_EQ(can_->send(command(11)), CanIoStatus::kOk);
  EXPECT_EQ(can_->link_status().refused_send_streak, 0u);
}

TEST_F(SocketCanRecoveryTest, StaleQueuedCommandsAreFlushedAfterARefusedSendStreak) {
  kernel_.acknowledged = false;
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_EQ(can_->send(command(i)), CanIoStatus::kOk);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(can_->send(command(10)), CanIoStatus::kWouldBlock);
  EXPECT_EQ(can_->counts().flushes, 1u);
  EXPECT_TRUE(kernel_.tx_queue.empty());
  kernel_.restore_acknowledgement();
  // None of the ten commands from before the outage goes out as a fresh one.
  EXPECT_TRUE(kernel_.on_the_bus.empty());
  EXPECT_EQ(can_->send(command(12)), CanIoStatus::kOk);
  ASSERT_EQ(kernel_.on_the_bus.size(), 1u);
  EXPECT_EQ(kernel_.on_the_bus[0].data[0], 12);
}

TEST_F(SocketCanRecoveryTest, ReceiveQueueOverflowIsReportedBeforeTheFrameThatCarriedIt) {
  can_frame data = command(5);
  data.can_id = 0x110;
  CanReceiveMeta meta;
  meta.has_drop_count = true;
  meta.drop_count = 7;
  deliver(data, meta);
  deliver(data, meta);  // the count is cumulative: no news
  meta.drop_count = 9;
  deliver(crtl(CAN_ERR_CRTL_TX_PASSIVE), meta);
  ASSERT_EQ(receive(), CanIoStatus::kBusError);
  EXPECT_TRUE(received_.error.rx_overflow);
  ASSERT_EQ(receive(), CanIoStatus::kOk);
  EXPECT_EQ(received_.frame.can_id, 0x110u);
  ASSERT_EQ(receive(), CanIoStatus::kOk);
  ASSERT_EQ(receive(), CanIoStatus::kBusError);
  EXPECT_TRUE(received_.error.rx_overflow);
  ASSERT_EQ(receive(), CanIoStatus::kBusError);  // the passive frame itself, still applied
  EXPECT_TRUE(received_.error.error_passive);
  EXPECT_EQ(can_->bus_state(), CanBusState::kErrorPassive);
  EXPECT_EQ(receive(), CanIoStatus::kWouldBlock);
  EXPECT_EQ(can_->counts().receive_drops, 9u);
  EXPECT_EQ(can_->link_status().receive_drops, 9u);
}

TEST_F(SocketCanRecoveryTest, DropCountWrapsAroundWithoutAFalseFlood) {
  CanReceiveMeta meta;
  meta.has_drop_count = true;
  meta.drop_count = 0xFFFFFFFEu;
  deliver(command(0), meta);
  meta.drop_count = 3;
  deliver(command(1), meta);
  for (int i = 0; i < 4; ++i) receive();
  EXPECT_EQ(can_->counts().receive_drops, 0xFFFFFFFEull + 5);
}

// Uptime 30 days, wall clock in 2025: the kernel's CLOCK_REALTIME stamp comes out on
// CLOCK_MONOTONIC, with the 3 ms the frame waited in the queue.
TEST_F(SocketCanRecoveryTest, ReceiveStampIsOnTheMonotonicClockAndKeepsTheQueueTime) {
  CanReceiveMeta meta;
  meta.kernel_realtime_ns = kernel_.realtime_ns() - 3'000'000;
  deliver(command(0), meta);
  ASSERT_EQ(receive(), CanIoStatus::kOk);
  EXPECT_EQ(received_.timestamp_ns, kThirtyDaysNs - 3'000'000);
  EXPECT_TRUE(can_->timestamps_are_monotonic());
  EXPECT_EQ(can_->counts().stamp_fallbacks, 0u);
}

TEST_F(SocketCanRecoveryTest, StampAcrossAWallClockStepFallsBackToTheReadTime) {
  CanReceiveMeta meta;
  meta.kernel_realtime_ns = kernel_.realtime_ns() - 1'000'000;
  kernel_.realtime_minus_monotonic -= 37'000'000'000;  // chrony steps the clock back 37 s
  deliver(command(0), meta);
  ASSERT_EQ(receive(), CanIoStatus::kOk);
  EXPECT_EQ(received_.timestamp_ns, kThirtyDaysNs);
  EXPECT_EQ(can_->counts().stamp_fallbacks, 1u);
}

TEST(SocketCanOpenTest, MissingAfCanAndMissingInterfaceAreNamed) {
  test::ScriptedCanSocketCalls kernel;
  kernel.socket_error = -EAFNOSUPPORT;
  auto opened = SocketCanTransport::open({"can0", {}, true}, kernel);
  EXPECT_EQ(opened.transport, nullptr);
  EXPECT_NE(opened.error.find("no AF_CAN support"), std::string::npos) << opened.error;
  kernel.socket_error = 0;
  opened = SocketCanTransport::open({"can7", {}, true}, kernel);
  EXPECT_EQ(opened.transport, nullptr);
  EXPECT_NE(opened.error.find("no interface can7"), std::string::npos) << opened.error;
  EXPECT_EQ(kernel.open_sockets, 0);
}

}  // namespace
}  // namespace hitch::can
