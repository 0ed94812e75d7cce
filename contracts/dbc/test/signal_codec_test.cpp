#include "contracts/dbc/signal_codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "contracts/dbc/dbc_parser.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::can_bus {
namespace {

CanDatabase database(const char* body) {
  CanDatabase db;
  const DbcParseResult result = parse_dbc(std::string("BU_: N\n") + body, db);
  EXPECT_TRUE(result.ok) << result.line << ": " << result.message;
  return db;
}

TEST(SignalCodecTest, IntelSignalReadsLittleEndianBits) {
  const CanDatabase db = database("BO_ 1 M: 8 N\n SG_ S : 12|12@1+ (1,0) [0|0] \"\" N\n");
  can_frame frame{};
  frame.len = 8;
  frame.data[1] = 0xB0;  // bits 12..15 = 0xB
  frame.data[2] = 0x3A;  // bits 16..23 = 0x3A
  EXPECT_EQ(extract_raw(db.messages[0].signals[0], frame.data), 0x3ABu);
}

TEST(SignalCodecTest, MotorolaSignalReadsBigEndianFromItsMsb) {
  // start bit 7 is the MSB of byte 0; 12 bits run through byte 0 and the high nibble of byte 1.
  const CanDatabase db = database("BO_ 1 M: 8 N\n SG_ S : 7|12@0+ (1,0) [0|0] \"\" N\n");
  can_frame frame{};
  frame.len = 8;
  frame.data[0] = 0xAB;
  frame.data[1] = 0xC0;
  EXPECT_EQ(extract_raw(db.messages[0].signals[0], frame.data), 0xABCu);
}

TEST(SignalCodecTest, MotorolaSignalStartingMidByte) {
  // start bit 3 (byte 0, bit 3) with 8 bits: byte 0 bits 3..0, then byte 1 bits 7..4.
  const CanDatabase db = database("BO_ 1 M: 2 N\n SG_ S : 3|8@0+ (1,0) [0|0] \"\" N\n");
  can_frame frame{};
  frame.len = 2;
  frame.data[0] = 0x0D;
  frame.data[1] = 0x70;
  EXPECT_EQ(extract_raw(db.messages[0].signals[0], frame.data), 0xD7u);
}

TEST(SignalCodecTest, SignedSignalAppliesScaleAndOffset) {
  const CanDatabase db = database("BO_ 1 M: 2 N\n SG_ S : 0|16@1- (0.5,10) [0|0] \"\" N\n");
  const SignalDef& signal = db.messages[0].signals[0];
  EXPECT_DOUBLE_EQ(raw_to_physical(signal, 0xFFFF), 9.5);   // -1 * 0.5 + 10
  EXPECT_DOUBLE_EQ(raw_to_physical(signal, 0x8000), -16374.0);
  EXPECT_DOUBLE_EQ(raw_to_physical(signal, 0x0004), 12.0);
}

TEST(SignalCodecTest, EncodeThenDecodeRoundTripsEveryByteOrder) {
  const CanDatabase db = database(
      "BO_ 1 M: 8 N\n"
      " SG_ A : 0|16@1- (0.001,0) [-10|10] \"\" N\n"
      " SG_ B : 23|16@0- (0.001,0) [-10|10] \"\" N\n"
      " SG_ C : 32|3@1+ (1,0) [0|7] \"\" N\n"
      " SG_ D : 47|9@0+ (0.25,-20) [0|0] \"\" N\n");
  const MessageDef& message = db.messages[0];
  const std::array<double, 4> in{-3.217, 9.999, 5.0, 12.75};
  can_frame frame{};
  ASSERT_EQ(encode_message(message, in, 0, frame), EncodeStatus::kOk);
  EXPECT_EQ(frame.can_id, 1u);
  EXPECT_EQ(frame.len, 8);
  std::array<double, 4> out{};
  decode_signals(message, frame, out);
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_NEAR(out[i], in[i], 1e-9) << message.signals[i].name;
}

TEST(SignalCodecTest, EncodeRefusesOutOfRangeAndNonFinite) {
  const CanDatabase db = database("BO_ 1 M: 2 N\n SG_ A : 0|8@1+ (1,0) [0|100] \"\" N\n SG_ B : 8|4@1- (1,0) [0|0] \"\" N\n");
  const SignalDef& a = db.messages[0].signals[0];
  const SignalDef& b = db.messages[0].signals[1];
  std::uint64_t raw = 0;
  EXPECT_EQ(physical_to_raw(a, 101.0, raw), EncodeStatus::kOutOfRange);
  EXPECT_EQ(physical_to_raw(a, std::nan(""), raw), EncodeStatus::kNotFinite);
  EXPECT_EQ(physical_to_raw(b, 8.0, raw), EncodeStatus::kOutOfRange);  // 4-bit signed: -8..7
  ASSERT_EQ(physical_to_raw(b, -8.0, raw), EncodeStatus::kOk);
  EXPECT_EQ(raw, 0x8u);
  can_frame frame{};
  const std::array<double, 1> too_few{1.0};
  EXPECT_EQ(encode_message(db.messages[0], too_few, 0, frame), EncodeStatus::kWrongSignalCount);
}

TEST(SignalCodecTest, SixtyFourBitSignalKeepsEveryBit) {
  const CanDatabase db = database("BO_ 1 M: 8 N\n SG_ A : 0|64@1+ (1,0) [0|0] \"\" N\n");
  can_frame frame{};
  for (int i = 0; i < 8; ++i) frame.data[i] = static_cast<std::uint8_t>(0x11 * (i + 1));
  EXPECT_EQ(extract_raw(db.messages[0].signals[0], frame.data), 0x8877665544332211ull);
  std::uint64_t raw = 0;
  EXPECT_EQ(physical_to_raw(db.messages[0].signals[0], 18446744073709551616.0, raw), EncodeStatus::kOutOfRange);
}

TEST(SignalCodecTest, DecodeDoesNotAllocate) {
  const CanDatabase db = database("BO_ 1 M: 8 N\n SG_ A : 0|16@1- (0.001,0) [-10|10] \"\" N\n SG_ B : 23|16@0- (0.001,0) [-10|10] \"\" N\n");
  can_frame frame{};
  frame.len = 8;
  std::array<double, 2> out{};
  hitch::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    frame.data[0] = static_cast<std::uint8_t>(i);
    decode_signals(db.messages[0], frame, out);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::can_bus
