#include "contracts/dbc/e2e_checksum.hpp"

#include <gtest/gtest.h>

#include <array>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"

namespace hitch::can_bus {
namespace {

TEST(E2eChecksumTest, Crc8SaeJ1850CheckValue) {
  const std::uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8_sae_j1850(text, sizeof(text)), 0x4B);
  EXPECT_EQ(crc8_sae_j1850(nullptr, 0), 0x00);  // 0xFF ^ 0xFF
}

class E2eMessageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const DbcParseResult result = parse_dbc(
        "BU_: N\n"
        "BO_ 288 A: 4 N\n SG_ Checksum : 0|8@1+ (1,0) [0|255] \"\" N\n SG_ AliveCounter : 8|4@1+ (1,0) [0|15] \"\" N\n"
        " SG_ V : 16|16@1- (0.0001,0) [-1.5|1.5] \"rad\" N\n"
        "BO_ 289 B: 4 N\n SG_ Checksum : 0|8@1+ (1,0) [0|255] \"\" N\n SG_ AliveCounter : 8|4@1+ (1,0) [0|15] \"\" N\n"
        " SG_ V : 16|16@1- (0.0001,0) [-1.5|1.5] \"rad\" N\n",
        db_);
    ASSERT_TRUE(result.ok) << result.message;
  }
  CanDatabase db_;
};

TEST_F(E2eMessageTest, ChecksumCoversTheId) {
  const std::array<double, 3> values{0, 0, 0.25};
  can_frame a{};
  can_frame b{};
  ASSERT_EQ(encode_message(*db_.find(288), values, 3, a), EncodeStatus::kOk);
  ASSERT_EQ(encode_message(*db_.find(289), values, 3, b), EncodeStatus::kOk);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(a.data[i], b.data[i]);
  EXPECT_NE(a.data[0], b.data[0]);  // same payload, different id: different checksum
  EXPECT_EQ(a.data[0], message_checksum(*db_.find(288), a));
}

TEST_F(E2eMessageTest, EverySingleBitFlipIsDetected) {
  const std::array<double, 3> values{0, 0, -0.75};
  can_frame good{};
  ASSERT_EQ(encode_message(*db_.find(288), values, 9, good), EncodeStatus::kOk);
  for (int bit = 0; bit < 32; ++bit) {
    can_frame bad = good;
    bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1u << (bit % 8)));
    EXPECT_NE(bad.data[0], message_checksum(*db_.find(288), bad)) << "bit " << bit;
  }
}

}  // namespace
}  // namespace hitch::can_bus
