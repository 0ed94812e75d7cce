#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "components/can_bus/dbc_parser.hpp"
#include "components/can_bus/signal_codec.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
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

}  // namespace
}  // namespace hitch::vehicle_io
