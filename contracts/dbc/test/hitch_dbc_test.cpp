// The vehicle's own database, schemas/hitch.dbc: what the issue asks it to carry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <numbers>
#include <string>

#include "contracts/dbc/dbc_parser.hpp"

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

// The standby supervisor's stop has ids of its own, below the controller's (they win
// arbitration), sent by its own node, each with the signals, ranges, cycle and timeout of the
// command it stands in for, received by the same actuator.
TEST_F(HitchDbcTest, TheStandbyStopHasItsOwnIdsBelowTheControllers) {
  for (const auto& [standby_name, command_name] :
       {std::pair{"StandbyTractorSteerCmd", "TractorSteerCmd"}, std::pair{"StandbyTrailerSteerCmd", "TrailerSteerCmd"},
        std::pair{"StandbySpeedValveCmd", "SpeedValveCmd"}}) {
    const MessageDef* standby = db_.find(std::string_view(standby_name));
    const MessageDef* command = db_.find(std::string_view(command_name));
    ASSERT_NE(standby, nullptr) << standby_name;
    ASSERT_NE(command, nullptr) << command_name;
    EXPECT_LT(standby->id, 0x100u) << standby_name;  // below every controller id
    EXPECT_EQ(standby->sender, "HITCH_STANDBY");
    EXPECT_EQ(command->sender, "HITCH_CTRL");
    EXPECT_EQ(standby->dlc, command->dlc);
    EXPECT_EQ(standby->cycle_time_ms, command->cycle_time_ms);
    EXPECT_EQ(standby->timeout_ms, command->timeout_ms);
    ASSERT_EQ(standby->signals.size(), command->signals.size());
    for (std::size_t i = 0; i < command->signals.size(); ++i) {
      EXPECT_EQ(standby->signals[i].name, command->signals[i].name);
      EXPECT_EQ(standby->signals[i].start_bit, command->signals[i].start_bit);
      EXPECT_EQ(standby->signals[i].length, command->signals[i].length);
      EXPECT_EQ(standby->signals[i].scale, command->signals[i].scale);
      EXPECT_EQ(standby->signals[i].minimum, command->signals[i].minimum);
      EXPECT_EQ(standby->signals[i].maximum, command->signals[i].maximum);
      EXPECT_EQ(standby->signals[i].receivers, command->signals[i].receivers);
    }
  }
  const MessageDef* heartbeat = db_.find(std::string_view("HeartbeatStandby"));
  ASSERT_NE(heartbeat, nullptr);
  EXPECT_EQ(heartbeat->sender, "HITCH_STANDBY");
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

// The parser skips VAL_ (hitch decodes states as numbers); DBC tools (cantools, SavvyCAN)
// show them by name, so each enumerated signal carries its table. Read here from the text:
// message id and signal -> the raw values named.
std::map<std::pair<std::uint32_t, std::string>, std::set<long>> value_tables(const std::string& path) {
  std::ifstream in(path);
  std::map<std::pair<std::uint32_t, std::string>, std::set<long>> tables;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VAL_ ", 0) != 0) continue;
    std::istringstream fields(line.substr(5));
    std::uint32_t id = 0;
    std::string signal;
    fields >> id >> signal;
    auto& values = tables[{id, signal}];
    for (std::string token; fields >> token && token != ";";) {
      values.insert(std::stol(token));
      std::string description;
      std::getline(fields, description, '"');  // up to the opening quote
      std::getline(fields, description, '"');  // the name
      EXPECT_FALSE(description.empty()) << line;
    }
  }
  return tables;
}

// Enumerated: an unsigned integer code without unit or scaling (states, enables), other than
// the alive counter and the checksum, which are numbers.
bool is_enumerated(const SignalDef& signal) {
  return signal.unit.empty() && signal.scale == 1.0 && signal.offset == 0.0 && !signal.is_signed &&
         signal.name != "AliveCounter" && signal.name != "Checksum";
}

TEST_F(HitchDbcTest, EveryEnumeratedSignalNamesEachOfItsValues) {
  const auto tables = value_tables(dbc_path());
  std::size_t state_signals = 0;
  for (const MessageDef& message : db_.messages) {
    for (const SignalDef& signal : message.signals) {
      const bool is_state = signal.name.size() > 5 && signal.name.ends_with("State");
      state_signals += is_state ? 1 : 0;
      if (!is_enumerated(signal)) {
        EXPECT_FALSE(is_state) << message.name << "." << signal.name << " is a state but not an unsigned code";
        continue;
      }
      const auto table = tables.find({message.id, signal.name});
      if (table == tables.end()) {
        ADD_FAILURE() << message.name << "." << signal.name << " has no VAL_ table";
        continue;
      }
      ASSERT_TRUE(signal.has_range()) << message.name << "." << signal.name;
      for (long value = static_cast<long>(signal.minimum); value <= static_cast<long>(signal.maximum); ++value) {
        EXPECT_TRUE(table->second.contains(value)) << message.name << "." << signal.name << " leaves " << value << " unnamed";
      }
    }
  }
  // ActuatorState twice, SensorState, EncoderState, six heartbeats' NodeState.
  EXPECT_GE(state_signals, 10U);
  // No table for a signal the database does not have (a typo in an id or a name).
  for (const auto& [key, values] : tables) {
    const MessageDef* message = nullptr;
    for (const MessageDef& m : db_.messages) {
      if (m.id == key.first) message = &m;
    }
    ASSERT_NE(message, nullptr) << "VAL_ " << key.first;
    EXPECT_GE(message->signal_index(key.second), 0) << "VAL_ " << key.first << " " << key.second;
  }
}

}  // namespace
}  // namespace hitch::can_bus
