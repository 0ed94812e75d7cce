// The vehicle's own database, schemas/hitch.dbc: what the issue asks it to carry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>
#include <string>

#include "components/can_bus/dbc_parser.hpp"

namespace hitch::can_bus {
namespace {

std::string dbc_path() {
  const char* root = std::getenv("HITCH_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/schemas/hitch.dbc";
}

class HitchDbcTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(load_dbc_file(dbc_path(), db_, error)) << error;
  }
  CanDatabase db_;
};

TEST_F(HitchDbcTest, CarriesEveryMessageOfTheVehicle) {
  for (const char* name : {"TractorSteerCmd", "TractorSteerFb", "TrailerSteerCmd", "TrailerSteerFb", "HitchAngle",
                           "WheelEncoders", "SpeedValveCmd"}) {
    EXPECT_NE(db_.find(std::string_view(name)), nullptr) << name;
  }
}

TEST_F(HitchDbcTest, EveryMessageHasCounterChecksumAndTimeout) {
  for (const MessageDef& message : db_.messages) {
    EXPECT_GE(message.counter_index, 0) << message.name;
    EXPECT_GE(message.checksum_index, 0) << message.name;
    EXPECT_GT(message.timeout_ms, 0u) << message.name;
    EXPECT_GT(message.cycle_time_ms, 0u) << message.name;
    EXPECT_LE(message.id, 0x7FFu) << message.name;
  }
}

TEST_F(HitchDbcTest, EveryNodeSendsAHeartbeat) {
  for (const std::string& node : db_.nodes) {
    bool found = false;
    for (const MessageDef& message : db_.messages) {
      found = found || (message.sender == node && message.name.rfind("Heartbeat", 0) == 0);
    }
    EXPECT_TRUE(found) << node;
  }
}

TEST_F(HitchDbcTest, SteeringRangesMatchThePaperBounds) {
  // Paper section 3: -35 deg <= delta_t <= 35 deg, -25 deg <= delta_i <= 25 deg.
  const MessageDef* tractor = db_.find(std::string_view("TractorSteerCmd"));
  const MessageDef* trailer = db_.find(std::string_view("TrailerSteerCmd"));
  ASSERT_NE(tractor, nullptr);
  ASSERT_NE(trailer, nullptr);
  const SignalDef& delta_t = tractor->signals[static_cast<std::size_t>(tractor->signal_index("SteerAngleCmd"))];
  const SignalDef& delta_i = trailer->signals[static_cast<std::size_t>(trailer->signal_index("SteerAngleCmd"))];
  EXPECT_NEAR(delta_t.maximum, 35.0 * std::numbers::pi / 180.0, 1e-4);
  EXPECT_NEAR(delta_i.maximum, 25.0 * std::numbers::pi / 180.0, 1e-4);
  EXPECT_EQ(delta_t.unit, "rad");
  EXPECT_EQ(tractor->timeout_ms, 200u);  // actuators hold and brake after 200 ms
}

TEST_F(HitchDbcTest, WheelSpeedsAreMotorola) {
  const MessageDef* encoders = db_.find(std::string_view("WheelEncoders"));
  ASSERT_NE(encoders, nullptr);
  EXPECT_EQ(encoders->signals[static_cast<std::size_t>(encoders->signal_index("VehicleSpeed"))].byte_order, ByteOrder::kMotorola);
}

}  // namespace
}  // namespace hitch::can_bus
