#include "framework/can/can_error_frame.hpp"

#include "framework/can/can_frame_compat.hpp"

#include <gtest/gtest.h>

namespace hitch::can {
namespace {

TEST(CanErrorFrameTest, DecodesBusOff) {
  const CanErrorReport report = decode_error_frame(make_bus_off_error_frame());
  EXPECT_TRUE(report.bus_off);
  EXPECT_FALSE(report.controller_problem);
  EXPECT_EQ(next_bus_state(CanBusState::kErrorActive, report), CanBusState::kBusOff);
}

TEST(CanErrorFrameTest, DecodesControllerPassiveAndCounters) {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT;
  frame.len = CAN_ERR_DLC;
  frame.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  frame.data[6] = 130;
  frame.data[7] = 12;
  const CanErrorReport report = decode_error_frame(frame);
  EXPECT_TRUE(report.controller_problem);
  EXPECT_TRUE(report.error_passive);
  EXPECT_FALSE(report.error_warning);
  ASSERT_TRUE(report.has_error_counters);
  EXPECT_EQ(report.tx_error_count, 130);
  EXPECT_EQ(report.rx_error_count, 12);
  EXPECT_EQ(next_bus_state(CanBusState::kErrorWarning, report), CanBusState::kErrorPassive);
}

TEST(CanErrorFrameTest, DecodesProtocolViolationAndTransceiver) {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK;
  frame.data[2] = CAN_ERR_PROT_STUFF;
  frame.data[3] = CAN_ERR_PROT_LOC_DATA;
  frame.data[4] = CAN_ERR_TRX_CANH_SHORT_TO_GND;
  const CanErrorReport report = decode_error_frame(frame);
  EXPECT_TRUE(report.protocol_violation);
  EXPECT_EQ(report.protocol_type, CAN_ERR_PROT_STUFF);
  EXPECT_EQ(report.protocol_location, CAN_ERR_PROT_LOC_DATA);
  EXPECT_EQ(report.transceiver_status, CAN_ERR_TRX_CANH_SHORT_TO_GND);
  EXPECT_TRUE(report.no_ack);
  EXPECT_FALSE(report.bus_off);
}

TEST(CanErrorFrameTest, RestartReturnsToErrorActive) {
  const CanErrorReport report = decode_error_frame(make_restarted_error_frame());
  EXPECT_TRUE(report.restarted);
  EXPECT_EQ(next_bus_state(CanBusState::kBusOff, report), CanBusState::kErrorActive);
}

TEST(CanErrorFrameTest, ControllerBitsAreTheAbsoluteState) {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  frame.data[1] = CAN_ERR_CRTL_RX_WARNING;
  // Error counters falling back below 128: the kernel reports warning, and warning it is.
  EXPECT_EQ(next_bus_state(CanBusState::kErrorPassive, decode_error_frame(frame)), CanBusState::kErrorWarning);
  EXPECT_EQ(next_bus_state(CanBusState::kErrorActive, decode_error_frame(frame)), CanBusState::kErrorWarning);
  frame.data[1] = CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_PASSIVE;
  EXPECT_EQ(next_bus_state(CanBusState::kErrorWarning, decode_error_frame(frame)), CanBusState::kErrorPassive);
}

TEST(CanErrorFrameTest, OverflowOnlyControllerFrameKeepsTheState) {
  const CanErrorReport report = decode_error_frame(make_rx_overflow_error_frame());
  EXPECT_TRUE(report.rx_overflow);
  EXPECT_EQ(next_bus_state(CanBusState::kErrorPassive, report), CanBusState::kErrorPassive);
}

// The kernel's sequence for a node whose counters climb to passive and back: warning,
// passive, warning, active.
TEST(CanErrorFrameTest, KernelSequenceUpToPassiveAndBackEndsErrorActive) {
  const std::uint8_t steps[] = {CAN_ERR_CRTL_TX_WARNING, CAN_ERR_CRTL_TX_PASSIVE, CAN_ERR_CRTL_TX_WARNING,
                                CAN_ERR_CRTL_ACTIVE};
  const CanBusState expected[] = {CanBusState::kErrorWarning, CanBusState::kErrorPassive, CanBusState::kErrorWarning,
                                  CanBusState::kErrorActive};
  CanBusState state = CanBusState::kErrorActive;
  for (std::size_t i = 0; i < 4; ++i) {
    can_frame frame{};
    frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT;
    frame.data[1] = steps[i];
    state = next_bus_state(state, decode_error_frame(frame));
    EXPECT_EQ(state, expected[i]) << "step " << i;
  }
}

TEST(CanErrorFrameTest, DataFrameDecodesToNothing) {
  can_frame frame{};
  frame.can_id = 0x040;  // same bits as CAN_ERR_BUSOFF, but no error flag
  const CanErrorReport report = decode_error_frame(frame);
  EXPECT_FALSE(report.bus_off);
}

}  // namespace
}  // namespace hitch::can
