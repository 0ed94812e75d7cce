#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdlib>
#include <string>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "components/vehicle_io/io_settings.hpp"
#include "framework/can/inprocess_can_bus.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::vehicle_io {
namespace {

class CanLinksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("HITCH_SOURCE_DIR");
    std::string error;
    ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db_, error)) << error;
    ASSERT_EQ(commands_.configure(db_, bus_.endpoint(0)), "");
    ASSERT_EQ(sensors_.configure(db_, bus_.endpoint(0)), "");
    node_.configure(db_, 100'000'000);
  }

  // Frames the other endpoint received at now, through its receiver set.
  void drain_node(std::int64_t now) {
    can::CanReceived r;
    while (bus_.endpoint(1).receive(r) == can::CanIoStatus::kOk) node_.on_frame(r.frame, now);
  }

  double last(std::uint32_t id, const char* signal) const {
    const auto* rx = node_.find(id);
    return rx->values()[static_cast<std::size_t>(rx->message().signal_index(signal))];
  }

  can_bus::CanDatabase db_;
  can::InProcessCanBus bus_{can::InProcessCanBusConfig{3, 256, 1}};
  CanActuatorLink commands_;
  CanSensorLink sensors_;
  can_bus::CanReceiverSet node_;
};

TEST_F(CanLinksTest, CommandsGoOutOnTheDbcCycleWithCountersAndCrc) {
  for (int k = 0; k < 100; ++k) {
    bus_.set_time_ns(k * 10'000'000LL);
    commands_.step(k * 10'000'000LL, ActuatorCommands{0.1, -0.05, 30.0, true}, ControllerNodeState::kOperational);
    drain_node(k * 10'000'000LL);
  }
  EXPECT_EQ(node_.find(0x100)->faults().accepted, 50u);  // 20 ms
  EXPECT_EQ(node_.find(0x102)->faults().accepted, 50u);
  EXPECT_EQ(node_.find(0x701)->faults().accepted, 10u);  // 100 ms
  EXPECT_EQ(node_.find(0x100)->faults().faults(), 0u);    // every counter and CRC right
  EXPECT_NEAR(last(0x100, "SteerAngleCmd"), 0.1, 1e-4);
  EXPECT_NEAR(last(0x101, "SteerAngleCmd"), -0.05, 1e-4);
  EXPECT_NEAR(last(0x102, "ValveOpeningCmd"), 30.0, 0.01);
  EXPECT_EQ(last(0x701, "NodeState"), 1.0);
}

TEST_F(CanLinksTest, OutOfRangeSteeringIsClampedToTheStopAndCounted) {
  bus_.set_time_ns(0);
  commands_.step(0, ActuatorCommands{1.0, 0.0, 0.0, true}, ControllerNodeState::kOperational);
  drain_node(0);
  EXPECT_NEAR(last(0x100, "SteerAngleCmd"), 0.6109, 1e-4);
  EXPECT_EQ(commands_.tractor().counts().clamped, 1u);
}

TEST_F(CanLinksTest, NonFiniteCommandIsWithheldAndCounted) {
  bus_.set_time_ns(0);
  commands_.step(0, ActuatorCommands{std::nan(""), 0.0, 0.0, true}, ControllerNodeState::kOperational);
  drain_node(0);
  EXPECT_FALSE(node_.find(0x100)->has_value());
  EXPECT_TRUE(node_.find(0x101)->has_value());
  EXPECT_EQ(commands_.tractor().counts().not_finite, 1u);
}

TEST_F(CanLinksTest, SensorLinkReportsNothingValidBeforeTheFirstFrame) {
  sensors_.poll(0);
  const auto m = sensors_.measurement(MeasuredSignal::kSpeed, 0);
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(std::isnan(m.value));
  EXPECT_TRUE(std::isinf(m.age_s));
}

TEST_F(CanLinksTest, SensorLinkCountsACorruptedFrameAgainstItsMessage) {
  const auto* message = db_.find("HitchAngle");
  can_frame frame{};
  const double values[4] = {0, 0, 1, 0.1};
  ASSERT_EQ(can_bus::encode_message(*message, std::span<const double>(values, 4), 0, frame), can_bus::EncodeStatus::kOk);
  bus_.set_time_ns(0);
  ASSERT_EQ(bus_.endpoint(1).send(frame), can::CanIoStatus::kOk);
  frame.data[2] ^= 0x04;
  ASSERT_EQ(bus_.endpoint(1).send(frame), can::CanIoStatus::kOk);
  sensors_.poll(0);
  const auto m = sensors_.measurement(MeasuredSignal::kHitchAngle, 0);
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(m.value, 0.1, 1e-4);  // the good frame's value survives the bad one
  EXPECT_EQ(m.faults, 1u);
  EXPECT_EQ(sensors_.counts().rejected_frames, 1u);
}

TEST_F(CanLinksTest, SensorLinkSeesBusOff) {
  ASSERT_TRUE(bus_.inject_bus_off(0, 50'000'000));
  sensors_.poll(0);
  EXPECT_EQ(sensors_.bus_state(), can::CanBusState::kBusOff);
  EXPECT_EQ(sensors_.counts().bus_off_events, 1u);
}

TEST_F(CanLinksTest, PollAndStepDoNotAllocate) {
  for (int k = 0; k < 10; ++k) commands_.step(k * 10'000'000LL, ActuatorCommands{}, ControllerNodeState::kOperational);
  testing::AllocationCounter counter;
  for (int k = 10; k < 60; ++k) {
    bus_.set_time_ns(k * 10'000'000LL);
    commands_.step(k * 10'000'000LL, ActuatorCommands{0.1, 0.1, 10.0, true}, ControllerNodeState::kOperational);
    sensors_.poll(k * 10'000'000LL);
    (void)sensors_.measurement(MeasuredSignal::kSpeed, k * 10'000'000LL);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

constexpr std::int64_t kThirtyDaysNs = 30LL * 24 * 3600 * 1'000'000'000;

// A transport whose sends are refused and whose frames carry a monotonic receive stamp, as
// SocketCAN's do.
class ScriptedTransport final : public can::CanTransport {
 public:
  can::CanIoStatus send(const can_frame& frame) noexcept override {
    if (refuse) return can::CanIoStatus::kWouldBlock;
    sent.push_back(frame);
    return can::CanIoStatus::kOk;
  }
  can::CanIoStatus receive(can::CanReceived& out) noexcept override {
    if (inbox.empty()) return can::CanIoStatus::kWouldBlock;
    out = inbox.front();
    inbox.erase(inbox.begin());
    return can::CanIoStatus::kOk;
  }
  can::CanBusState bus_state() const noexcept override { return can::CanBusState::kErrorActive; }
  bool timestamps_are_monotonic() const noexcept override { return true; }

  bool refuse = false;
  std::vector<can_frame> sent;
  std::vector<can::CanReceived> inbox;
};

TEST_F(CanLinksTest, FirstCommandIsDueAtTheFirstTickOfA30DayUptime) {
  ScriptedTransport transport;
  CanActuatorLink link;
  ASSERT_EQ(link.configure(db_, transport), "");
  const std::int64_t first_tick = kThirtyDaysNs + 7'000'000;
  link.step(first_tick, ActuatorCommands{}, ControllerNodeState::kOperational);
  EXPECT_EQ(transport.sent.size(), 4u);
  // The cycle grid starts at the first tick, not at the boot.
  EXPECT_EQ(link.tractor().next_due_ns(), first_tick + 20'000'000);
  EXPECT_EQ(link.heartbeat().next_due_ns(), first_tick + 100'000'000);
}

TEST_F(CanLinksTest, LateTickSkipsTheMissedCyclesOntoTheGrid) {
  CyclicFrameSender sender;
  ASSERT_EQ(sender.configure(db_, "TractorSteerCmd", 0), "");
  ScriptedTransport transport;
  EXPECT_TRUE(sender.send_if_due(transport, kThirtyDaysNs + 5'000'000));
  EXPECT_EQ(sender.next_due_ns(), kThirtyDaysNs + 20'000'000);
  EXPECT_EQ(transport.sent.size(), 1u);
}

TEST_F(CanLinksTest, ActuatorLinkCountsRefusedSendsInARowUntilOneGoesOut) {
  ScriptedTransport transport;
  CanActuatorLink link;
  ASSERT_EQ(link.configure(db_, transport), "");
  transport.refuse = true;
  for (int k = 0; k < 3; ++k) link.step(k * 20'000'000LL, ActuatorCommands{}, ControllerNodeState::kOperational);
  EXPECT_EQ(link.refused_send_streak(), 4u + 3u + 3u);  // heartbeat only on the first tick
  transport.refuse = false;
  link.step(60'000'000, ActuatorCommands{}, ControllerNodeState::kOperational);
  EXPECT_EQ(link.refused_send_streak(), 0u);
}

TEST_F(CanLinksTest, SensorLinkAgesAFrameFromItsMonotonicReceiveStamp) {
  ScriptedTransport transport;
  CanSensorLink link;
  ASSERT_EQ(link.configure(db_, transport), "");
  const auto* message = db_.find("HitchAngle");
  const double values[4] = {0, 0, 1, 0.1};
  can::CanReceived r;
  ASSERT_EQ(can_bus::encode_message(*message, std::span<const double>(values, 4), 0, r.frame), can_bus::EncodeStatus::kOk);
  const std::int64_t now = kThirtyDaysNs;
  r.timestamp_ns = now - 40'000'000;  // waited 40 ms in the kernel's queue
  transport.inbox.push_back(r);
  link.poll(now);
  const auto m = link.measurement(MeasuredSignal::kHitchAngle, now);
  EXPECT_NEAR(m.age_s, 0.040, 1e-9);
  EXPECT_TRUE(m.valid);
}

TEST_F(CanLinksTest, SensorLinkReportsTheLinkStateOfItsTransport) {
  EXPECT_TRUE(sensors_.link_status().link_up);
  EXPECT_EQ(sensors_.link_status().refused_send_streak, 0u);
}

TEST(CanReceiveIdsTest, TheControllerReceivesEveryOtherNodesMessage) {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  can_bus::CanDatabase db;
  std::string error;
  ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db, error)) << error;
  const auto ids = ids_received_by(db, "HITCH_CTRL");
  auto has = [&](std::uint32_t id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
  EXPECT_TRUE(has(0x110));
  EXPECT_TRUE(has(0x120));
  EXPECT_TRUE(has(0x130));
  EXPECT_TRUE(has(0x702));
  EXPECT_FALSE(has(0x100));  // its own commands
  EXPECT_FALSE(has(0x701));  // its own heartbeat
}

}  // namespace
}  // namespace hitch::vehicle_io
