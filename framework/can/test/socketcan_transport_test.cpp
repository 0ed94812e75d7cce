#include "framework/can/socketcan_transport.hpp"

#include <net/if.h>

#include <gtest/gtest.h>

namespace hitch::can {
namespace {

// These tests need a kernel with AF_CAN and a vcan0 interface
// (`modprobe vcan; ip link add vcan0 type vcan; ip link set vcan0 up`).
bool vcan0_present() { return socketcan_available() && ::if_nametoindex("vcan0") != 0; }

TEST(SocketCanTransportTest, OpenReportsMissingAfCanClearly) {
  if (socketcan_available()) GTEST_SKIP() << "this kernel has AF_CAN; the refusal path is not reachable";
  const SocketCanOpenResult result = SocketCanTransport::open({"can0", {0x100}, true});
  EXPECT_EQ(result.transport, nullptr);
  EXPECT_NE(result.error.find("no AF_CAN support"), std::string::npos) << result.error;
}

TEST(SocketCanTransportTest, RefusesExtendedFilterIds) {
  const SocketCanOpenResult result = SocketCanTransport::open({"vcan0", {0x800}, true});
  EXPECT_EQ(result.transport, nullptr);
  EXPECT_NE(result.error.find("not an 11-bit id"), std::string::npos) << result.error;
}

TEST(SocketCanTransportTest, RefusesUnknownInterface) {
  if (!socketcan_available()) GTEST_SKIP() << "AF_CAN is missing on this kernel: SocketCAN cannot be opened";
  const SocketCanOpenResult result = SocketCanTransport::open({"nosuchcan9", {}, true});
  EXPECT_EQ(result.transport, nullptr);
  EXPECT_NE(result.error.find("no interface nosuchcan9"), std::string::npos) << result.error;
}

TEST(SocketCanTransportTest, FilteredFrameCrossesVcanWithTimestamp) {
  if (!vcan0_present()) GTEST_SKIP() << "AF_CAN or vcan0 is missing on this machine: SocketCAN not exercised";
  SocketCanOpenResult sender = SocketCanTransport::open({"vcan0", {}, true});
  SocketCanOpenResult receiver = SocketCanTransport::open({"vcan0", {0x120}, true});
  ASSERT_NE(sender.transport, nullptr) << sender.error;
  ASSERT_NE(receiver.transport, nullptr) << receiver.error;
  can_frame other{};
  other.can_id = 0x121;
  other.len = 1;
  can_frame wanted{};
  wanted.can_id = 0x120;
  wanted.len = 2;
  wanted.data[0] = 0xAB;
  wanted.data[1] = 0xCD;
  ASSERT_EQ(sender.transport->send(other), CanIoStatus::kOk);
  ASSERT_EQ(sender.transport->send(wanted), CanIoStatus::kOk);
  CanReceived received;
  CanIoStatus status = CanIoStatus::kWouldBlock;
  for (int i = 0; i < 1000 && status == CanIoStatus::kWouldBlock; ++i) status = receiver.transport->receive(received);
  ASSERT_EQ(status, CanIoStatus::kOk);
  EXPECT_EQ(received.frame.can_id, 0x120u);  // 0x121 was filtered out by the kernel
  EXPECT_EQ(received.frame.data[1], 0xCD);
  EXPECT_GT(received.timestamp_ns, 0);
  EXPECT_EQ(receiver.transport->receive(received), CanIoStatus::kWouldBlock);
}

TEST(SocketCanTransportTest, SendRefusesMalformedFrame) {
  if (!vcan0_present()) GTEST_SKIP() << "AF_CAN or vcan0 is missing on this machine: SocketCAN not exercised";
  SocketCanOpenResult sender = SocketCanTransport::open({"vcan0", {}, true});
  ASSERT_NE(sender.transport, nullptr) << sender.error;
  can_frame frame{};
  frame.can_id = 0x100;
  frame.len = 9;
  EXPECT_EQ(sender.transport->send(frame), CanIoStatus::kInvalidFrame);
}

}  // namespace
}  // namespace hitch::can
