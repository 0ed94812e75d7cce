#include "components/can_bus/can_receiver.hpp"

#include <gtest/gtest.h>

#include <array>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/e2e_checksum.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "framework/can/inprocess_can_bus.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::can_bus {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class CanReceiverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const DbcParseResult result = parse_dbc(
        "BU_: CTRL SENSOR\n"
        "BO_ 288 HitchAngle: 4 SENSOR\n"
        " SG_ Checksum : 0|8@1+ (1,0) [0|255] \"\" CTRL\n"
        " SG_ AliveCounter : 8|4@1+ (1,0) [0|15] \"\" CTRL\n"
        " SG_ SensorState : 12|4@1+ (1,0) [0|2] \"\" CTRL\n"
        " SG_ HitchAngle : 16|16@1- (0.0001,0) [-1.5708|1.5708] \"rad\" CTRL\n"
        "BO_ 304 Plain: 1 SENSOR\n"
        " SG_ Byte : 0|8@1+ (1,0) [0|0] \"\" CTRL\n"
        "BA_ \"HitchTimeoutMs\" BO_ 288 100;\n",
        db_);
    ASSERT_TRUE(result.ok) << result.message;
    receivers_.configure(db_, 50 * kMs);
  }

  can_frame hitch_angle(double angle_rad, std::uint8_t counter, double state = 1) const {
    const std::array<double, 4> values{0, 0, state, angle_rad};
    can_frame frame{};
    EXPECT_EQ(encode_message(*db_.find(288), values, counter, frame), EncodeStatus::kOk);
    return frame;
  }

  // A frame with a value the encoder would refuse, with a valid checksum.
  can_frame hitch_angle_raw(std::int16_t raw, std::uint8_t counter) const {
    can_frame frame = hitch_angle(0.0, counter);
    frame.data[2] = static_cast<std::uint8_t>(raw & 0xFF);
    frame.data[3] = static_cast<std::uint8_t>((raw >> 8) & 0xFF);
    frame.data[0] = message_checksum(*db_.find(288), frame);
    return frame;
  }

  const MessageReceiver& hitch() const { return *receivers_.find(288); }

  CanDatabase db_;
  CanReceiverSet receivers_;
};

TEST_F(CanReceiverTest, AcceptsValidFrameAndKeepsValueWithAge) {
  const FrameCheck check = receivers_.on_frame(hitch_angle(0.1234, 0), 10 * kMs);
  EXPECT_TRUE(check.accepted());
  EXPECT_EQ(check.checksum, ChecksumVerdict::kOk);
  EXPECT_EQ(check.counter, CounterVerdict::kFirst);
  ASSERT_TRUE(hitch().has_value());
  EXPECT_NEAR(hitch().values()[3], 0.1234, 1e-12);
  EXPECT_EQ(hitch().age_ns(25 * kMs), 15 * kMs);
  EXPECT_FALSE(hitch().is_stale(25 * kMs));
  EXPECT_EQ(hitch().timeout_ns(), 100 * kMs);  // from HitchTimeoutMs
  EXPECT_EQ(hitch().faults().faults(), 0u);
}

TEST_F(CanReceiverTest, CounterAdvancingByOneModSixteenIsOk) {
  for (int i = 0; i < 40; ++i) {
    const FrameCheck check = receivers_.on_frame(hitch_angle(0.0, static_cast<std::uint8_t>(i % 16)), i * kMs);
    EXPECT_TRUE(check.accepted()) << i;
    if (i > 0) {
      EXPECT_EQ(check.counter, CounterVerdict::kOk) << i;
    }
  }
  EXPECT_EQ(hitch().faults().accepted, 40u);
  EXPECT_EQ(hitch().faults().faults(), 0u);
}

TEST_F(CanReceiverTest, RepeatedCounterIsRejectedAndCounted) {
  receivers_.on_frame(hitch_angle(0.1, 5), 0);
  const FrameCheck check = receivers_.on_frame(hitch_angle(0.2, 5), 1 * kMs);
  EXPECT_EQ(check.fault, FrameFault::kCounterRepeat);
  EXPECT_EQ(check.counter, CounterVerdict::kRepeat);
  EXPECT_EQ(hitch().faults().counter_repeat, 1u);
  EXPECT_NEAR(hitch().values()[3], 0.1, 1e-12);  // the repeated frame's value was not taken
}

TEST_F(CanReceiverTest, SkippedCounterIsAcceptedAndCountsLostFrames) {
  receivers_.on_frame(hitch_angle(0.1, 14), 0);
  const FrameCheck check = receivers_.on_frame(hitch_angle(0.2, 2), 1 * kMs);  // 15, 0, 1 lost
  EXPECT_TRUE(check.accepted());
  EXPECT_EQ(check.counter, CounterVerdict::kSkip);
  EXPECT_EQ(hitch().faults().counter_skip, 1u);
  EXPECT_EQ(hitch().faults().frames_lost, 3u);
  EXPECT_NEAR(hitch().values()[3], 0.2, 1e-12);
}

TEST_F(CanReceiverTest, BadChecksumIsRejectedAndCounted) {
  can_frame frame = hitch_angle(0.3, 0);
  frame.data[3] ^= 0x01;
  const FrameCheck check = receivers_.on_frame(frame, 0);
  EXPECT_EQ(check.fault, FrameFault::kBadChecksum);
  EXPECT_EQ(check.checksum, ChecksumVerdict::kMismatch);
  EXPECT_EQ(hitch().faults().bad_checksum, 1u);
  EXPECT_FALSE(hitch().has_value());
}

TEST_F(CanReceiverTest, WrongDlcIsRejectedAndCounted) {
  can_frame frame = hitch_angle(0.3, 0);
  frame.len = 3;
  EXPECT_EQ(receivers_.on_frame(frame, 0).fault, FrameFault::kBadDlc);
  EXPECT_EQ(hitch().faults().bad_dlc, 1u);
}

TEST_F(CanReceiverTest, PhysicalValueOutsideDbcRangeIsRejected) {
  const FrameCheck check = receivers_.on_frame(hitch_angle_raw(16000, 0), 0);  // 1.6 rad > 1.5708
  EXPECT_EQ(check.fault, FrameFault::kOutOfRange);
  EXPECT_EQ(check.out_of_range_signal, 3);
  EXPECT_EQ(hitch().faults().out_of_range, 1u);
  EXPECT_FALSE(hitch().has_value());
  EXPECT_TRUE(receivers_.on_frame(hitch_angle_raw(15708, 1), 0).accepted());  // exactly at the bound
}

TEST_F(CanReceiverTest, TimeoutIsCountedOnceAndCounterResynchronises) {
  receivers_.on_frame(hitch_angle(0.0, 3), 0);
  receivers_.check_timeouts(100 * kMs);
  EXPECT_EQ(hitch().faults().timeouts, 0u);
  receivers_.check_timeouts(101 * kMs);
  receivers_.check_timeouts(150 * kMs);
  EXPECT_EQ(hitch().faults().timeouts, 1u);
  EXPECT_TRUE(hitch().is_stale(150 * kMs));
  EXPECT_EQ(hitch().age_ns(150 * kMs), 150 * kMs);
  const FrameCheck check = receivers_.on_frame(hitch_angle(0.0, 3), 160 * kMs);  // same counter after a reboot
  EXPECT_TRUE(check.accepted());
  EXPECT_EQ(check.counter, CounterVerdict::kFirst);
  EXPECT_FALSE(hitch().is_stale(160 * kMs));
}

TEST_F(CanReceiverTest, MessageWithoutTimeoutAttributeUsesConfiguredDefault) {
  EXPECT_EQ(receivers_.find(304)->timeout_ns(), 50 * kMs);
}

TEST_F(CanReceiverTest, UnknownAndNonStandardFramesAreCounted) {
  can_frame unknown{};
  unknown.can_id = 0x555;
  EXPECT_EQ(receivers_.on_frame(unknown, 0).fault, FrameFault::kUnknownId);
  can_frame extended = hitch_angle(0.0, 0);
  extended.can_id |= CAN_EFF_FLAG;
  EXPECT_EQ(receivers_.on_frame(extended, 0).fault, FrameFault::kNotStandard);
  EXPECT_EQ(receivers_.counts().unknown_id, 1u);
  EXPECT_EQ(receivers_.counts().not_standard, 1u);
}

TEST_F(CanReceiverTest, EveryFrameCorruptedOnTheBusIsCaught) {
  hitch::can::InProcessCanBus bus({2, 64, 2024});
  ASSERT_TRUE(bus.faults().add_rule({hitch::can::kEveryId, 0.0, 0.5, 0.0, 0}));
  std::uint64_t rejected = 0;
  for (int i = 0; i < 400; ++i) {
    bus.set_time_ns(i * kMs);
    ASSERT_EQ(bus.endpoint(0).send(hitch_angle(0.5, static_cast<std::uint8_t>(i % 16))), hitch::can::CanIoStatus::kOk);
    hitch::can::CanReceived got;
    while (bus.endpoint(1).receive(got) == hitch::can::CanIoStatus::kOk) {
      const FrameCheck check = receivers_.on_frame(got.frame, got.timestamp_ns);
      if (!check.accepted()) ++rejected;
      if (check.accepted()) {
        EXPECT_NEAR(hitch().values()[3], 0.5, 1e-12);
      }
    }
  }
  EXPECT_GT(bus.faults().counts().corrupted, 150u);
  EXPECT_EQ(hitch().faults().bad_checksum, bus.faults().counts().corrupted);
  EXPECT_EQ(rejected, bus.faults().counts().corrupted);
}

TEST_F(CanReceiverTest, CheckingFramesDoesNotAllocate) {
  std::array<can_frame, 16> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i] = hitch_angle(0.01 * static_cast<double>(i), static_cast<std::uint8_t>(i));
  can_frame corrupt = frames[0];
  corrupt.data[2] ^= 0x10;
  hitch::testing::AllocationCounter counter;
  for (int i = 0; i < 160; ++i) {
    receivers_.on_frame(frames[static_cast<std::size_t>(i % 16)], i * kMs);
    receivers_.on_frame(corrupt, i * kMs);
    receivers_.check_timeouts(i * kMs);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(hitch().faults().accepted, 160u);
}

}  // namespace
}  // namespace hitch::can_bus
