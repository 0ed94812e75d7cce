// The actuator ECUs' own check of a command frame: what it accepts and what it refuses.
#include "hil/pxi/ecu_command_check.hpp"

#include <gtest/gtest.h>

#include <array>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/e2e_checksum.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::hil::pxi {
namespace {

constexpr const char* kDbc =
    "VERSION \"\"\nBU_: CTRL ECU\n"
    "BO_ 256 SteerCmd: 4 CTRL\n"
    " SG_ Checksum : 0|8@1+ (1,0) [0|255] \"\" ECU\n"
    " SG_ AliveCounter : 8|4@1+ (1,0) [0|15] \"\" ECU\n"
    " SG_ Enable : 12|1@1+ (1,0) [0|1] \"\" ECU\n"
    " SG_ SteerAngleCmd : 16|16@1- (0.0001,0) [-0.6109|0.6109] \"rad\" ECU\n";
constexpr std::int64_t kTimeout_ns = 200'000'000;

class EcuCommandCheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto parsed = can_bus::parse_dbc(kDbc, db_);
    ASSERT_TRUE(parsed.ok) << parsed.line << ": " << parsed.message;
    message_ = db_.find("SteerCmd");
    ASSERT_NE(message_, nullptr);
    ASSERT_TRUE(check_.configure(*message_, kTimeout_ns));
    angle_ = message_->signal_index("SteerAngleCmd");
  }
  can_frame frame(std::uint8_t counter, double angle_rad) const {
    const std::array<double, 4> values{0.0, 0.0, 1.0, angle_rad};
    can_frame f{};
    EXPECT_EQ(can_bus::encode_message(*message_, values, counter, f), can_bus::EncodeStatus::kOk);
    return f;
  }
  can_bus::CanDatabase db_;
  const can_bus::MessageDef* message_ = nullptr;
  EcuCommandCheck check_;
  int angle_ = -1;
};

TEST_F(EcuCommandCheckTest, AcceptsAValidFrameAndKeepsItsValuesAndTime) {
  EXPECT_FALSE(check_.has_value());
  ASSERT_TRUE(check_.accept(frame(3, 0.25), 1'000));
  EXPECT_TRUE(check_.has_value());
  EXPECT_NEAR(check_.value(angle_), 0.25, 1e-4);
  EXPECT_EQ(check_.age_ns(51'000), 50'000);
}

TEST_F(EcuCommandCheckTest, RefusesAWrongLengthAndABadChecksumKeepingTheLastValue) {
  ASSERT_TRUE(check_.accept(frame(1, 0.1), 0));
  can_frame short_frame = frame(2, 0.2);
  short_frame.len = 3;
  EXPECT_FALSE(check_.accept(short_frame, 10));
  can_frame corrupt = frame(2, 0.2);
  corrupt.data[2] ^= 0x01;  // one bit of the angle: the checksum no longer matches
  EXPECT_FALSE(check_.accept(corrupt, 10));
  EXPECT_NEAR(check_.value(angle_), 0.1, 1e-4);
  EXPECT_EQ(check_.age_ns(10), 10);
}

TEST_F(EcuCommandCheckTest, RefusesARepeatedCounterAndAcceptsAGap) {
  ASSERT_TRUE(check_.accept(frame(5, 0.1), 0));
  EXPECT_FALSE(check_.accept(frame(5, 0.2), 10'000'000));  // frozen sender
  EXPECT_TRUE(check_.accept(frame(9, 0.3), 20'000'000));   // frames lost, this one is valid
  EXPECT_NEAR(check_.value(angle_), 0.3, 1e-4);
}

TEST_F(EcuCommandCheckTest, ResynchronisesTheCounterAfterTheTimeout) {
  ASSERT_TRUE(check_.accept(frame(7, 0.1), 0));
  EXPECT_FALSE(check_.accept(frame(7, 0.1), kTimeout_ns));          // still fresh: a repeat
  EXPECT_TRUE(check_.accept(frame(7, 0.2), 2 * kTimeout_ns + 1));   // silent past the timeout
}

TEST_F(EcuCommandCheckTest, RefusesAValueOutsideTheDbcRange) {
  // A sender that writes raw bits beyond [-0.6109|0.6109] (they fit the signal's 16 bits) and a
  // correct checksum over them: only the range check can refuse it.
  const auto with_raw_angle = [&](std::uint64_t raw, std::uint8_t counter) {
    can_frame f = frame(counter, 0.0);
    can_bus::insert_raw(message_->signals[static_cast<std::size_t>(angle_)], raw, f.data);
    can_bus::insert_raw(message_->signals[static_cast<std::size_t>(message_->checksum_index)],
                        can_bus::message_checksum(*message_, f), f.data);
    return f;
  };
  EXPECT_FALSE(check_.accept(with_raw_angle(7000, 1), 0));  // 0.7 rad
  EXPECT_FALSE(check_.has_value());
  ASSERT_TRUE(check_.accept(with_raw_angle(6000, 2), 0));   // 0.6 rad: the same frame in range
  EXPECT_NEAR(check_.value(angle_), 0.6, 1e-9);
}

TEST_F(EcuCommandCheckTest, CheckingFramesDoesNotAllocate) {
  const can_frame a = frame(1, 0.1);
  const can_frame b = frame(2, -0.1);
  hitch::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    check_.accept(i % 2 == 0 ? a : b, i * 10'000'000);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::hil::pxi
