#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "framework/can/inprocess_can_bus.hpp"
#include "hil/pxi/node_frame_sender.hpp"

namespace hitch::hil::pxi {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// The emulated hitch sensor's HitchAngle (20 ms cycle) sent on endpoint 1, read on endpoint 0.
class NodeFrameSenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("HITCH_SOURCE_DIR");
    std::string error;
    ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db_, error)) << error;
    message_ = db_.find("HitchAngle");
    ASSERT_NE(message_, nullptr);
  }

  // The frames that reached endpoint 0 since the last call: their alive counters.
  std::vector<int> received_counters() {
    std::vector<int> counters;
    can::CanReceived rx;
    std::vector<double> values(message_->signals.size());
    const int counter = message_->signal_index("AliveCounter");
    while (bus_.endpoint(0).receive(rx) == can::CanIoStatus::kOk) {
      can_bus::decode_signals(*message_, rx.frame, values);
      counters.push_back(static_cast<int>(values[static_cast<std::size_t>(counter)]));
    }
    return counters;
  }

  // Steps 1 ms ticks over [from, to) ms, sending when due; the ticks at which a frame went out.
  std::vector<std::int64_t> run(NodeFrameSender& sender, std::int64_t from_ms, std::int64_t to_ms) {
    std::vector<std::int64_t> sent_at;
    for (std::int64_t t = from_ms; t < to_ms; ++t) {
      bus_.set_time_ns(t * kMs);
      if (sender.send_if_due(bus_.endpoint(1), t * kMs)) sent_at.push_back(t);
    }
    return sent_at;
  }

  can_bus::CanDatabase db_;
  const can_bus::MessageDef* message_ = nullptr;
  can::InProcessCanBus bus_{can::InProcessCanBusConfig{2, 64, 1}};
};

TEST_F(NodeFrameSenderTest, TheGridStartsAtTheFirstTickWhenNoTimeIsNamed) {
  NodeFrameSender sender;
  ASSERT_EQ(sender.configure(db_, "HitchAngle"), "");
  EXPECT_EQ(sender.period_ns(), 20 * kMs);
  // A clock far from zero (CLOCK_MONOTONIC after boot): the first tick sends, then every 20 ms.
  const std::int64_t boot_ms = 123'457;
  EXPECT_TRUE(sender.due(boot_ms * kMs));
  EXPECT_EQ(run(sender, boot_ms, boot_ms + 61), (std::vector<std::int64_t>{boot_ms, boot_ms + 20, boot_ms + 40,
                                                                           boot_ms + 60}));
  EXPECT_FALSE(sender.due((boot_ms + 79) * kMs));
  EXPECT_TRUE(sender.due((boot_ms + 80) * kMs));
}

TEST_F(NodeFrameSenderTest, ANamedFirstTimeHoldsTheFramesUntilThen) {
  NodeFrameSender sender;
  ASSERT_EQ(sender.configure(db_, "HitchAngle", 5 * kMs), "");
  EXPECT_FALSE(sender.due(4 * kMs));
  EXPECT_EQ(run(sender, 0, 50), (std::vector<std::int64_t>{5, 25, 45}));
}

TEST_F(NodeFrameSenderTest, MissedCyclesCollapseIntoOneAndTheGridResumes) {
  NodeFrameSender sender;
  ASSERT_EQ(sender.configure(db_, "HitchAngle"), "");
  EXPECT_EQ(run(sender, 0, 1), (std::vector<std::int64_t>{0}));
  // A late tick at 73 ms (cycles 20, 40 and 60 missed) sends once; the next is 80 ms, on the grid.
  bus_.set_time_ns(73 * kMs);
  EXPECT_TRUE(sender.send_if_due(bus_.endpoint(1), 73 * kMs));
  EXPECT_FALSE(sender.due(79 * kMs));
  EXPECT_EQ(run(sender, 74, 101), (std::vector<std::int64_t>{80, 100}));
  EXPECT_EQ(sender.counts().sent, 4u);
}

TEST_F(NodeFrameSenderTest, TheAliveCounterCountsFramesSentModulo16AndSkipsAreSilent) {
  NodeFrameSender sender;
  ASSERT_EQ(sender.configure(db_, "HitchAngle"), "");
  const int angle = sender.signal("HitchAngle");
  ASSERT_GE(angle, 0);
  sender.set(angle, 0.1);
  run(sender, 0, 20 * 18);  // 18 frames: counters 0..15, 0, 1
  std::vector<int> expected;
  for (int i = 0; i < 18; ++i) expected.push_back(i % 16);
  EXPECT_EQ(received_counters(), expected);
  // A silent cycle takes its slot on the grid and sends nothing; the counter does not advance.
  EXPECT_TRUE(sender.skip_if_due(360 * kMs));
  EXPECT_FALSE(sender.due(379 * kMs));
  EXPECT_TRUE(received_counters().empty());
  EXPECT_EQ(run(sender, 379, 381), (std::vector<std::int64_t>{380}));
  EXPECT_EQ(received_counters(), (std::vector<int>{2}));
}

TEST_F(NodeFrameSenderTest, OutOfRangeValuesAreClampedAndNonFiniteOnesWithheld) {
  NodeFrameSender sender;
  ASSERT_EQ(sender.configure(db_, "HitchAngle"), "");
  const int angle = sender.signal("HitchAngle");
  sender.set(angle, 3.0);  // the DBC range is +-1.5708 rad
  bus_.set_time_ns(0);
  ASSERT_TRUE(sender.send(bus_.endpoint(1)));
  can::CanReceived rx;
  ASSERT_EQ(bus_.endpoint(0).receive(rx), can::CanIoStatus::kOk);
  std::vector<double> values(message_->signals.size());
  can_bus::decode_signals(*message_, rx.frame, values);
  EXPECT_NEAR(values[static_cast<std::size_t>(angle)], 1.5708, 1e-4);
  EXPECT_EQ(sender.counts().clamped, 1u);

  sender.set(angle, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(sender.send(bus_.endpoint(1)));
  EXPECT_EQ(sender.counts().not_finite, 1u);
  EXPECT_EQ(bus_.endpoint(0).receive(rx), can::CanIoStatus::kWouldBlock);
}

TEST_F(NodeFrameSenderTest, AMessageTheDbcDoesNotHaveIsRefused) {
  NodeFrameSender sender;
  EXPECT_EQ(sender.configure(db_, "NoSuchMessage"), "the DBC has no message NoSuchMessage");
}

}  // namespace
}  // namespace hitch::hil::pxi
