#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/e2e_checksum.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "framework/can/inprocess_can_bus.hpp"
#include "hil/pxi/can_actuator_nodes.hpp"
#include "hil/pxi/can_sensor_nodes.hpp"

namespace hitch::hil::pxi {
namespace {

constexpr std::int64_t kNodeTick_ns = 10'000'000;

// Vehicle endpoint 0, the nodes on 1..5, a spare (test) endpoint 6.
class CanNodesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("HITCH_SOURCE_DIR");
    std::string error;
    ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db_, error)) << error;
    RichPlantConfig c;
    plant_ = std::make_unique<TractorTrailerPlant>(c, 0.0, 0.0, 0.0);
    ASSERT_EQ(actuators_.configure(db_, {&bus_.endpoint(1), &bus_.endpoint(2), &bus_.endpoint(3)}), "");
    ASSERT_EQ(sensors_.configure(db_, {&bus_.endpoint(1), &bus_.endpoint(2), &bus_.endpoint(4), &bus_.endpoint(5)},
                                 SensorNodesConfig{}),
              "");
    ASSERT_EQ(link_.configure(db_, bus_.endpoint(0)), "");
    ASSERT_EQ(commands_.configure(db_, bus_.endpoint(0)), "");
  }

  // One tick; commands sent when `command` is given.
  PlantInputs tick(const vehicle_io::ActuatorCommands* command) {
    const std::int64_t now = k_ * kNodeTick_ns;
    bus_.set_time_ns(now);
    sensors_.tick(now, *plant_, actuators_);
    link_.poll(now);
    if (command != nullptr) commands_.step(now, *command, vehicle_io::ControllerNodeState::kOperational);
    const PlantInputs inputs = actuators_.tick(now, *plant_);
    plant_->advance(inputs, 0.01);
    ++k_;
    return inputs;
  }

  std::int64_t now() const { return (k_ - 1) * kNodeTick_ns; }

  can_bus::CanDatabase db_;
  can::InProcessCanBus bus_{can::InProcessCanBusConfig{8, 256, 1}};
  std::unique_ptr<TractorTrailerPlant> plant_;
  CanActuatorNodes actuators_;
  CanSensorNodes sensors_;
  vehicle_io::CanSensorLink link_;
  vehicle_io::CanActuatorLink commands_;
  int k_ = 0;
};

TEST_F(CanNodesTest, ActuatorsHoldAndBrakeBeforeTheFirstCommand) {
  const PlantInputs in = tick(nullptr);
  EXPECT_TRUE(in.brake);
  EXPECT_EQ(in.valve_percent, 0.0);
  EXPECT_EQ(actuators_.state(ActuatorNode::kTractorSteer), ActuatorState::kReady);
}

TEST_F(CanNodesTest, ActuatorsPassAValidCommandToTheHardware) {
  const vehicle_io::ActuatorCommands c{0.2, -0.1, 40.0, true};
  const PlantInputs in = tick(&c);
  EXPECT_NEAR(in.tractor_steer_ref_rad, 0.2, 1e-4);  // 0.0001 rad resolution
  EXPECT_NEAR(in.trailer_steer_ref_rad, -0.1, 1e-4);
  EXPECT_NEAR(in.valve_percent, 40.0, 0.01);
  EXPECT_FALSE(in.brake);
  EXPECT_EQ(actuators_.state(ActuatorNode::kSpeedValve), ActuatorState::kActive);
}

TEST_F(CanNodesTest, ActuatorRejectsACommandWithABadChecksum) {
  const auto* message = db_.find("TractorSteerCmd");
  can_frame frame{};
  const double values[4] = {0, 0, 1, 0.3};
  ASSERT_EQ(can_bus::encode_message(*message, std::span<const double>(values, 4), 0, frame), can_bus::EncodeStatus::kOk);
  frame.data[0] ^= 0x01;  // the CRC byte
  bus_.set_time_ns(0);
  ASSERT_EQ(bus_.endpoint(6).send(frame), can::CanIoStatus::kOk);
  const PlantInputs in = actuators_.tick(0, *plant_);
  EXPECT_EQ(actuators_.counts(ActuatorNode::kTractorSteer).commands_rejected, 1u);
  EXPECT_EQ(actuators_.state(ActuatorNode::kTractorSteer), ActuatorState::kReady);
  EXPECT_EQ(in.tractor_steer_ref_rad, 0.0);
}

TEST_F(CanNodesTest, ActuatorsHoldWhenEnableIsZero) {
  vehicle_io::ActuatorCommands c{0.2, 0.0, 40.0, true};
  for (int i = 0; i < 50; ++i) tick(&c);
  c.enable = false;
  const double angle = plant_->state().delta_t_rad;
  const PlantInputs in = tick(&c);
  EXPECT_EQ(actuators_.state(ActuatorNode::kTractorSteer), ActuatorState::kHolding);
  EXPECT_NEAR(in.tractor_steer_ref_rad, angle, 0.01);
  EXPECT_TRUE(in.brake);
}

// The standby supervisor's stop on its own ids (240..242), from the spare endpoint, as
// supervisor/standby sends it: valve closed, steering held, Enable = 1.
void send_standby_stop(const can_bus::CanDatabase& db, can::CanTransport& bus, std::uint8_t counter, double tractor_rad) {
  for (const auto& [name, value] : {std::pair{"StandbySpeedValveCmd", 0.0}, std::pair{"StandbyTractorSteerCmd", tractor_rad},
                                    std::pair{"StandbyTrailerSteerCmd", 0.0}}) {
    const can_bus::MessageDef& m = *db.find(std::string_view(name));
    std::vector<double> physical(m.signals.size(), 0.0);
    physical[static_cast<std::size_t>(m.signal_index("Enable"))] = 1.0;
    physical[static_cast<std::size_t>(m.signals.size() - 1)] = value;  // the command value, last
    can_frame frame{};
    ASSERT_EQ(can_bus::encode_message(m, physical, counter, frame), can_bus::EncodeStatus::kOk);
    ASSERT_EQ(bus.send(frame), can::CanIoStatus::kOk);
  }
}

TEST_F(CanNodesTest, TheStandbyStopOverridesTheControllerWhileItIsFresh) {
  const vehicle_io::ActuatorCommands c{0.2, -0.1, 40.0, true};
  for (int i = 0; i < 5; ++i) tick(&c);
  EXPECT_NEAR(tick(&c).valve_percent, 40.0, 0.01);
  EXPECT_FALSE(actuators_.following_standby(ActuatorNode::kSpeedValve));
  // The controller keeps sending (a controller that lost DDS but not CAN); the stop wins.
  PlantInputs in{};
  for (int i = 0; i < 30; ++i) {
    if (i % 2 == 0) send_standby_stop(db_, bus_.endpoint(6), static_cast<std::uint8_t>((i / 2) & 0x0F), 0.05);
    in = tick(&c);
    EXPECT_EQ(in.valve_percent, 0.0) << i;
    EXPECT_NEAR(in.tractor_steer_ref_rad, 0.05, 1e-4) << i;
    EXPECT_NEAR(in.trailer_steer_ref_rad, 0.0, 1e-4) << i;
  }
  for (ActuatorNode node : {ActuatorNode::kTractorSteer, ActuatorNode::kTrailerSteer, ActuatorNode::kSpeedValve}) {
    EXPECT_TRUE(actuators_.following_standby(node));
    EXPECT_EQ(actuators_.counts(node).standby_accepted, 15u);
    EXPECT_EQ(actuators_.counts(node).standby_rejected, 0u);
  }
  // The stop is no longer sent (resumed): the controller's commands rule once it is stale (200 ms).
  // The last stop frame came at the loop's tick 28: it holds while it is up to 190 ms old and
  // is stale at 200 ms (its HitchTimeoutMs).
  for (int i = 0; i < 18; ++i) EXPECT_EQ(tick(&c).valve_percent, 0.0) << i;
  in = tick(&c);
  EXPECT_NEAR(in.valve_percent, 40.0, 0.01);
  EXPECT_NEAR(in.tractor_steer_ref_rad, 0.2, 1e-4);
  EXPECT_FALSE(actuators_.following_standby(ActuatorNode::kTractorSteer));
}

TEST_F(CanNodesTest, AStandbyStopFrameWithABadChecksumIsRejected) {
  const can_bus::MessageDef& m = *db_.find(std::string_view("StandbySpeedValveCmd"));
  std::vector<double> physical(m.signals.size(), 0.0);
  physical[static_cast<std::size_t>(m.signal_index("Enable"))] = 1.0;
  can_frame frame{};
  ASSERT_EQ(can_bus::encode_message(m, physical, 0, frame), can_bus::EncodeStatus::kOk);
  frame.data[0] ^= 0x5A;
  ASSERT_EQ(bus_.endpoint(6).send(frame), can::CanIoStatus::kOk);
  const vehicle_io::ActuatorCommands c{0.2, -0.1, 40.0, true};
  EXPECT_NEAR(tick(&c).valve_percent, 40.0, 0.01);
  EXPECT_EQ(actuators_.counts(ActuatorNode::kSpeedValve).standby_rejected, 1u);
  EXPECT_FALSE(actuators_.following_standby(ActuatorNode::kSpeedValve));
}

TEST_F(CanNodesTest, StuckActuatorReportsFaultAndFreezesTheCylinder) {
  const vehicle_io::ActuatorCommands c{0.3, 0.0, 40.0, true};
  for (int i = 0; i < 20; ++i) tick(&c);
  actuators_.set_stuck(ActuatorNode::kTractorSteer, true);
  tick(&c);
  const double frozen = plant_->state().delta_t_rad;
  for (int i = 0; i < 50; ++i) tick(&c);
  EXPECT_EQ(plant_->state().delta_t_rad, frozen);
  EXPECT_EQ(actuators_.state(ActuatorNode::kTractorSteer), ActuatorState::kFault);
  EXPECT_TRUE(link_.measurement(vehicle_io::MeasuredSignal::kTractorSteering, now()).node_reports_fault);
}

TEST_F(CanNodesTest, SensorsSendEachMessageAtItsDbcRate) {
  for (int i = 0; i < 100; ++i) tick(nullptr);  // 1 s
  const auto& receivers = link_.receivers();
  EXPECT_EQ(receivers.find(0x110)->faults().accepted, 50u);  // 20 ms
  EXPECT_EQ(receivers.find(0x120)->faults().accepted, 50u);
  EXPECT_EQ(receivers.find(0x130)->faults().accepted, 50u);
  EXPECT_EQ(receivers.find(0x704)->faults().accepted, 10u);  // heartbeats, 100 ms
  EXPECT_EQ(receivers.find(0x702)->faults().accepted, 10u);
  EXPECT_EQ(link_.counts().rejected_frames, 0u);
}

TEST_F(CanNodesTest, StuckSensorKeepsItsValueWhileTheTruthMoves) {
  const vehicle_io::ActuatorCommands c{0.0, 0.0, 40.0, true};
  for (int i = 0; i < 20; ++i) tick(&c);
  const double before = link_.measurement(vehicle_io::MeasuredSignal::kTractorSteering, now()).value;
  sensors_.set_fault(SensorChannel::kTractorSteering, SensorFault{true, 0.0, false, false});
  const vehicle_io::ActuatorCommands turn{0.4, 0.0, 40.0, true};
  for (int i = 0; i < 100; ++i) tick(&turn);
  const auto m = link_.measurement(vehicle_io::MeasuredSignal::kTractorSteering, now());
  EXPECT_EQ(m.value, before);
  EXPECT_TRUE(m.valid);  // fresh counters and CRCs: only the value is wrong
  EXPECT_GT(plant_->state().delta_t_rad, 0.35);
}

TEST_F(CanNodesTest, SilentSensorTimesOutAtTheLink) {
  for (int i = 0; i < 20; ++i) tick(nullptr);
  sensors_.set_fault(SensorChannel::kHitchAngle, SensorFault{false, 0.0, false, true});
  for (int i = 0; i < 9; ++i) tick(nullptr);
  EXPECT_TRUE(link_.measurement(vehicle_io::MeasuredSignal::kHitchAngle, now()).valid);  // 100 ms timeout
  for (int i = 0; i < 3; ++i) tick(nullptr);
  const auto m = link_.measurement(vehicle_io::MeasuredSignal::kHitchAngle, now());
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(m.stale);
  EXPECT_EQ(link_.receivers().find(0x120)->faults().timeouts, 1u);
}

TEST_F(CanNodesTest, InvalidSensorIsFlaggedByItsState) {
  sensors_.set_fault(SensorChannel::kSpeed, SensorFault{false, 0.0, true, false});
  for (int i = 0; i < 5; ++i) tick(nullptr);
  const auto m = link_.measurement(vehicle_io::MeasuredSignal::kSpeed, now());
  EXPECT_TRUE(m.node_reports_fault);
  EXPECT_FALSE(m.valid);
}

TEST_F(CanNodesTest, ExtraNoiseWidensTheReadings) {
  sensors_.set_fault(SensorChannel::kHitchAngle, SensorFault{false, 0.2, false, false});
  double sum_sq = 0.0;
  for (int i = 0; i < 200; ++i) {
    tick(nullptr);
    const double v = link_.measurement(vehicle_io::MeasuredSignal::kHitchAngle, now()).value;
    sum_sq += v * v;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / 200.0), 0.2, 0.04);  // the truth is 0 at standstill
}

}  // namespace
}  // namespace hitch::hil::pxi
