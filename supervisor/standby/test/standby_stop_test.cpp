#include "supervisor/standby/standby_stop.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "components/can_bus/dbc_parser.hpp"
#include "components/can_bus/e2e_checksum.hpp"
#include "components/can_bus/signal_codec.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::operator_io {
namespace {

class RecordingTransport final : public can::CanTransport {
 public:
  RecordingTransport() { frames.reserve(64); }
  can::CanIoStatus send(const can_frame& frame) noexcept override {
    if (frames.size() == frames.capacity()) return can::CanIoStatus::kWouldBlock;
    frames.push_back(frame);
    return can::CanIoStatus::kOk;
  }
  can::CanIoStatus receive(can::CanReceived&) noexcept override { return can::CanIoStatus::kWouldBlock; }
  can::CanBusState bus_state() const noexcept override { return can::CanBusState::kErrorActive; }
  std::vector<can_frame> frames;
};

class StandbyStopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(can_bus::load_dbc_file(HITCH_DBC_PATH, database_, error)) << error;
    ASSERT_TRUE(stop_.init(database_, error)) << error;
  }
  double signal(const can_frame& frame, const char* message_name, const char* signal_name) {
    const can_bus::MessageDef* message = database_.find(std::string_view(message_name));
    std::vector<double> values(message->signals.size());
    can_bus::decode_signals(*message, frame, values);
    return values[static_cast<std::size_t>(message->signal_index(signal_name))];
  }
  const can_frame* find(std::uint32_t id, std::size_t nth = 0) {
    for (const can_frame& frame : bus_.frames) {
      if (frame.can_id == id && nth-- == 0) return &frame;
    }
    return nullptr;
  }
  can_bus::CanDatabase database_;
  StandbyStop stop_;
  RecordingTransport bus_;
};

TEST_F(StandbyStopTest, ClosesSpeedValveAndHoldsBothSteeringAngles) {
  stop_.step(0, StopCommand{0.2, -0.1}, bus_);
  const can_frame* valve = find(258);
  const can_frame* tractor = find(256);
  const can_frame* trailer = find(257);
  ASSERT_TRUE(valve && tractor && trailer);
  EXPECT_EQ(signal(*valve, "SpeedValveCmd", "ValveOpeningCmd"), 0.0);
  EXPECT_EQ(signal(*valve, "SpeedValveCmd", "Enable"), 1.0);
  EXPECT_NEAR(signal(*tractor, "TractorSteerCmd", "SteerAngleCmd"), 0.2, 1e-4);
  EXPECT_NEAR(signal(*trailer, "TrailerSteerCmd", "SteerAngleCmd"), -0.1, 1e-4);
}

TEST_F(StandbyStopTest, FramesCarryValidChecksumAndAdvancingCounter) {
  stop_.step(0, StopCommand{}, bus_);
  stop_.step(20'000'000, StopCommand{}, bus_);
  const can_frame* first = find(258, 0);
  const can_frame* second = find(258, 1);
  ASSERT_TRUE(first && second);
  const can_bus::MessageDef& valve = *database_.find(258);
  EXPECT_EQ(first->data[0], can_bus::message_checksum(valve, *first));
  EXPECT_EQ(second->data[0], can_bus::message_checksum(valve, *second));
  EXPECT_EQ(signal(*second, "SpeedValveCmd", "AliveCounter"), signal(*first, "SpeedValveCmd", "AliveCounter") + 1);
}

TEST_F(StandbyStopTest, SendsEachMessageAtItsDbcCycleTime) {
  for (std::int64_t t_ns = 0; t_ns < 100'000'000; t_ns += 5'000'000) stop_.step(t_ns, StopCommand{}, bus_);
  EXPECT_EQ(stop_.sent().frames, 15u);  // 3 messages x 5 cycles of 20 ms
  EXPECT_EQ(stop_.sent().refused, 0u);
}

TEST_F(StandbyStopTest, StepDoesNotAllocate) {
  stop_.step(0, StopCommand{}, bus_);
  testing::AllocationCounter counter;
  stop_.step(20'000'000, StopCommand{0.1, 0.1}, bus_);
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(StandbyStopInitTest, RefusesDatabaseWithoutSpeedValve) {
  can_bus::CanDatabase empty;
  StandbyStop stop;
  std::string error;
  EXPECT_FALSE(stop.init(empty, error));
  EXPECT_EQ(error, "standby stop: the DBC lacks TractorSteerCmd with Enable and SteerAngleCmd");
}

}  // namespace
}  // namespace hitch::operator_io
