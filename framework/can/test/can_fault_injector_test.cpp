#include "framework/can/can_fault_injector.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace hitch::can {
namespace {

can_frame frame_with_id(std::uint32_t id) {
  can_frame frame{};
  frame.can_id = id;
  frame.len = 8;
  return frame;
}

std::vector<int> fates(std::uint64_t seed) {
  CanFaultInjector faults(seed);
  EXPECT_TRUE(faults.add_rule({kEveryId, 0.2, 0.2, 0.2, 5'000'000}));
  std::vector<int> out;
  for (int i = 0; i < 200; ++i) {
    can_frame frame = frame_with_id(0x100);
    const CanFaultDecision d = faults.apply(frame);
    out.push_back((d.drop ? 1 : 0) | (d.corrupted ? 2 : 0) | (d.delay_ns > 0 ? 4 : 0));
  }
  return out;
}

TEST(CanFaultInjectorTest, SameSeedSameFaults) {
  EXPECT_EQ(fates(7), fates(7));
  EXPECT_NE(fates(7), fates(8));
}

TEST(CanFaultInjectorTest, RuleAppliesToItsIdOnly) {
  CanFaultInjector faults(1);
  ASSERT_TRUE(faults.add_rule({0x120, 1.0, 0.0, 0.0, 0}));
  can_frame hitch_angle = frame_with_id(0x120);
  can_frame encoder = frame_with_id(0x130);
  EXPECT_TRUE(faults.apply(hitch_angle).drop);
  EXPECT_FALSE(faults.apply(encoder).drop);
  EXPECT_EQ(faults.counts().dropped, 1u);
}

TEST(CanFaultInjectorTest, CorruptionFlipsExactlyOneBit) {
  CanFaultInjector faults(3);
  ASSERT_TRUE(faults.add_rule({kEveryId, 0.0, 1.0, 0.0, 0}));
  for (int i = 0; i < 100; ++i) {
    can_frame frame = frame_with_id(0x100);
    const CanFaultDecision d = faults.apply(frame);
    ASSERT_TRUE(d.corrupted);
    int flipped = 0;
    for (int b = 0; b < 8; ++b) flipped += __builtin_popcount(frame.data[b]);
    EXPECT_EQ(flipped, 1);
  }
  EXPECT_EQ(faults.counts().corrupted, 100u);
}

TEST(CanFaultInjectorTest, DropRateFollowsProbability) {
  CanFaultInjector faults(11);
  ASSERT_TRUE(faults.add_rule({kEveryId, 0.25, 0.0, 0.0, 0}));
  int dropped = 0;
  for (int i = 0; i < 10000; ++i) {
    can_frame frame = frame_with_id(0x100);
    dropped += faults.apply(frame).drop ? 1 : 0;
  }
  EXPECT_NEAR(dropped / 10000.0, 0.25, 0.02);
}

TEST(CanFaultInjectorTest, RefusesInvalidRules) {
  CanFaultInjector faults(0);
  EXPECT_FALSE(faults.add_rule({kEveryId, 1.5, 0.0, 0.0, 0}));
  EXPECT_FALSE(faults.add_rule({kEveryId, 0.0, -0.1, 0.0, 0}));
  EXPECT_FALSE(faults.add_rule({kEveryId, 0.0, 0.0, 0.5, -1}));
}

}  // namespace
}  // namespace hitch::can
