#include "framework/can/can_frame_compat.hpp"

#include <gtest/gtest.h>

namespace hitch::can {
namespace {

// struct can_frame as <linux/can.h> declared it before Linux 5.11.
struct PreLen8CanFrame {
  canid_t can_id;
  std::uint8_t can_dlc;
  std::uint8_t pad, res0, res1;
  std::uint8_t data[8];
};

TEST(CanFrameCompatTest, LengthIsReadAndWrittenThroughEitherName) {
  PreLen8CanFrame old{};
  set_frame_length(old, 6);
  EXPECT_EQ(old.can_dlc, 6);
  EXPECT_EQ(frame_length(old), 6);
  EXPECT_EQ(frame_len8_dlc(old), 0);
  set_frame_len8_dlc(old, 12);  // no such field: nothing to write
  can_frame current{};
  set_frame_length(current, 8);
  set_frame_len8_dlc(current, 12);
  EXPECT_EQ(current.len, 8);
  EXPECT_EQ(frame_len8_dlc(current), 12);
}

TEST(CanFrameCompatTest, ErrorCounterClassIsTheKernelsBit) { EXPECT_EQ(CAN_ERR_CNT, 0x00000200U); }

}  // namespace
}  // namespace hitch::can
