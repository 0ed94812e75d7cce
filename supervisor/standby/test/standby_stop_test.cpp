#include "supervisor/standby/standby_stop.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/e2e_checksum.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "framework/can/test/scripted_can_socket_calls.hpp"
#include "supervisor/standby/supervisor_process.hpp"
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
  const can_frame* valve = find(242);
  const can_frame* tractor = find(240);
  const can_frame* trailer = find(241);
  ASSERT_TRUE(valve && tractor && trailer);
  EXPECT_EQ(signal(*valve, "StandbySpeedValveCmd", "ValveOpeningCmd"), 0.0);
  EXPECT_EQ(signal(*valve, "StandbySpeedValveCmd", "Enable"), 1.0);
  EXPECT_NEAR(signal(*tractor, "StandbyTractorSteerCmd", "SteerAngleCmd"), 0.2, 1e-4);
  EXPECT_NEAR(signal(*trailer, "StandbyTrailerSteerCmd", "SteerAngleCmd"), -0.1, 1e-4);
  // None on the controller's ids (256..258): both can be on the bus and never read as one.
  EXPECT_EQ(find(256), nullptr);
  EXPECT_EQ(find(257), nullptr);
  EXPECT_EQ(find(258), nullptr);
}

TEST_F(StandbyStopTest, FramesCarryValidChecksumAndAdvancingCounter) {
  stop_.step(0, StopCommand{}, bus_);
  stop_.step(20'000'000, StopCommand{}, bus_);
  const can_frame* first = find(242, 0);
  const can_frame* second = find(242, 1);
  ASSERT_TRUE(first && second);
  const can_bus::MessageDef& valve = *database_.find(242);
  EXPECT_EQ(first->data[0], can_bus::message_checksum(valve, *first));
  EXPECT_EQ(second->data[0], can_bus::message_checksum(valve, *second));
  EXPECT_EQ(signal(*second, "StandbySpeedValveCmd", "AliveCounter"), signal(*first, "StandbySpeedValveCmd", "AliveCounter") + 1);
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
  stop_.heartbeat(100'000'000, bus_);
  stop_.observe(bus_.frames.front(), 100'000'000);
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST_F(StandbyStopTest, HeartbeatGoesOutEvery100msStoppingOrNot) {
  for (std::int64_t t_ns = 0; t_ns < 300'000'000; t_ns += 10'000'000) stop_.heartbeat(t_ns, bus_);
  EXPECT_EQ(stop_.sent().heartbeats, 3u);
  EXPECT_EQ(stop_.sent().frames, 0u);  // no stop frames
  const can_frame* beat = find(0x707, 2);
  ASSERT_NE(beat, nullptr);
  EXPECT_EQ(signal(*beat, "HeartbeatStandby", "NodeState"), 1.0);  // operational
  EXPECT_EQ(signal(*beat, "HeartbeatStandby", "AliveCounter"), 2.0);
  EXPECT_EQ(beat->data[0], can_bus::message_checksum(*database_.find(0x707), *beat));
}

// What the stop reads: WheelEncoders' VehicleSpeed, valid (CRC) and fresh (its 100 ms timeout).
TEST_F(StandbyStopTest, VehicleSpeedIsTakenFromValidFreshWheelEncoderFrames) {
  const can_bus::MessageDef& encoders = *database_.find(std::string_view("WheelEncoders"));
  std::vector<double> physical(encoders.signals.size(), 0.0);
  physical[static_cast<std::size_t>(encoders.signal_index("VehicleSpeed"))] = 0.42;
  physical[static_cast<std::size_t>(encoders.signal_index("EncoderState"))] = 1.0;
  can_frame frame{};
  ASSERT_EQ(can_bus::encode_message(encoders, physical, 0, frame), can_bus::EncodeStatus::kOk);
  EXPECT_FALSE(stop_.vehicle_speed_mps(0).has_value());
  stop_.observe(frame, 1'000'000);
  ASSERT_TRUE(stop_.vehicle_speed_mps(2'000'000).has_value());
  EXPECT_NEAR(*stop_.vehicle_speed_mps(2'000'000), 0.42, 1e-3);
  EXPECT_FALSE(stop_.vehicle_speed_mps(1'000'000 + 100'000'000).has_value());  // stale after its timeout
  can_frame corrupted = frame;
  corrupted.data[0] ^= 0xFF;  // bad CRC
  physical[static_cast<std::size_t>(encoders.signal_index("VehicleSpeed"))] = 0.0;
  StandbyStop fresh;
  std::string error;
  ASSERT_TRUE(fresh.init(database_, error)) << error;
  fresh.observe(corrupted, 0);
  EXPECT_FALSE(fresh.vehicle_speed_mps(0).has_value());
}

// The standby's socket filter: only what the DBC addresses to it, so the kernel drops the rest
// of the bus (the controller's 100 Hz traffic) before it reaches the standby's queue.
TEST_F(StandbyStopTest, ItsSocketReceivesOnlyWheelEncoders) {
  EXPECT_EQ(receive_ids(database_, kStandbyNode), std::vector<std::uint32_t>{0x130});
  const can::SocketCanConfig config = standby_socketcan_config(database_, "can0");
  EXPECT_EQ(config.interface_name, "can0");
  EXPECT_EQ(config.ids, std::vector<std::uint32_t>{0x130});
  EXPECT_TRUE(config.receive_error_frames);  // its bus state
  // The controller's node, by the same rule, receives every other node's data.
  const auto controller = receive_ids(database_, "HITCH_CTRL");
  EXPECT_EQ(controller, (std::vector<std::uint32_t>{0x110, 0x111, 0x120, 0x130, 0x702, 0x703, 0x704, 0x705, 0x706}));
}

TEST_F(StandbyStopTest, ItsSocketSetsTheFilterInTheKernel) {
  can::test::ScriptedCanSocketCalls kernel;
  auto opened = can::SocketCanTransport::open(standby_socketcan_config(database_, "can0"), kernel);
  ASSERT_NE(opened.transport, nullptr) << opened.error;
  ASSERT_EQ(kernel.filters.size(), 1u);
  EXPECT_EQ(kernel.filters[0].can_id, 0x130u);
  EXPECT_EQ(kernel.filters[0].can_mask, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_TRUE(kernel.has_option(SOL_CAN_RAW, CAN_RAW_FILTER));
  EXPECT_TRUE(kernel.has_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER));
}

TEST(StandbyStopInitTest, RefusesDatabaseWithoutItsOwnStopMessages) {
  can_bus::CanDatabase empty;
  StandbyStop stop;
  std::string error;
  EXPECT_FALSE(stop.init(empty, error));
  EXPECT_EQ(error, "standby stop: the DBC lacks StandbyTractorSteerCmd with Enable and SteerAngleCmd");
}

TEST(StandbyStopInitTest, RefusesStopMessagesSentByAnotherNode) {
  can_bus::CanDatabase db;
  ASSERT_TRUE(can_bus::parse_dbc("BU_: HITCH_CTRL TRACTOR_STEER\n"
                                 "BO_ 240 StandbyTractorSteerCmd: 4 HITCH_CTRL\n"
                                 " SG_ Enable : 12|1@1+ (1,0) [0|1] \"\" TRACTOR_STEER\n"
                                 " SG_ SteerAngleCmd : 16|16@1- (0.0001,0) [-0.6|0.6] \"rad\" TRACTOR_STEER\n",
                                 db)
                  .ok);
  StandbyStop stop;
  std::string error;
  EXPECT_FALSE(stop.init(db, error));
  EXPECT_EQ(error, "standby stop: StandbyTractorSteerCmd is sent by HITCH_CTRL, not HITCH_STANDBY");
}

}  // namespace
}  // namespace hitch::operator_io
