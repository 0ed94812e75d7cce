#include "components/operator/command_auth.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "framework/dds/topics.hpp"

namespace hitch::operator_io {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000'000;

CommandKey key_of(std::uint8_t fill) { return CommandKey{std::vector<std::uint8_t>(32, fill)}; }

OperatorCommand signed_command(const CommandKey& key, hitch_msg_OperatorCommandKind kind, std::uint64_t sequence,
                               const char* mode = "") {
  OperatorCommand command{};
  dds::copy_bounded(command.operator_id, "alice");
  command.sequence_number = sequence;
  command.issued_unix_ns = kNow - 1'000'000'000;
  command.kind = kind;
  dds::copy_bounded(command.mode, mode);
  sign_command(key, command);
  return command;
}

TEST(CommandAuthTest, AcceptsSignedFreshCommand) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  EXPECT_EQ(verifier.verify(signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5), kNow), CommandVerdict::kAccepted);
  EXPECT_EQ(verifier.last_sequence("alice"), 5u);
}

TEST(CommandAuthTest, TagIsHmacSha256OverTheDocumentedLayout) {
  // Known answer computed independently (Python's hmac module) over "HITCHCM1", operator_id
  // as 32 bytes, sequence and issue time as 8 little-endian bytes, kind as 4, mode as 24.
  const auto tag = command_tag(key_of(1), signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5));
  std::string hex;
  for (const std::uint8_t byte : tag) {
    static const char* digits = "0123456789abcdef";
    hex += digits[byte >> 4];
    hex += digits[byte & 15];
  }
  EXPECT_EQ(hex, "eff6ce2b661040524791bf3e6a3cf15c87eaad7f79ccd159c2cca3420b89a517");
}

TEST(CommandAuthTest, TagCoversTheModeName) {
  const auto a = command_tag(key_of(1), signed_command(key_of(1), hitch_msg_COMMAND_REQUEST_MODE, 1, "DECENTRALIZED"));
  const auto b = command_tag(key_of(1), signed_command(key_of(1), hitch_msg_COMMAND_REQUEST_MODE, 1, "CENTRALIZED"));
  EXPECT_NE(a, b);
}

TEST(CommandAuthTest, RefusesCommandSignedWithAnotherKey) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  EXPECT_EQ(verifier.verify(signed_command(key_of(2), hitch_msg_COMMAND_ENGAGE, 5), kNow), CommandVerdict::kBadTag);
  EXPECT_EQ(verifier.last_sequence("alice"), 0u);
}

TEST(CommandAuthTest, RefusesCommandChangedAfterSigning) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  OperatorCommand command = signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5);
  command.kind = hitch_msg_COMMAND_RESUME;
  EXPECT_EQ(verifier.verify(command, kNow), CommandVerdict::kBadTag);
}

TEST(CommandAuthTest, RefusesReplayedSequenceNumber) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  const OperatorCommand command = signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5);
  ASSERT_EQ(verifier.verify(command, kNow), CommandVerdict::kAccepted);
  EXPECT_EQ(verifier.verify(command, kNow), CommandVerdict::kStaleSequence);
  EXPECT_EQ(verifier.verify(signed_command(key_of(1), hitch_msg_COMMAND_STOP, 4), kNow), CommandVerdict::kStaleSequence);
  EXPECT_EQ(verifier.verify(signed_command(key_of(1), hitch_msg_COMMAND_STOP, 6), kNow), CommandVerdict::kAccepted);
}

TEST(CommandAuthTest, RefusesCommandOlderThanMaxAge) {
  CommandVerifier verifier(key_of(1), CommandPolicy{10, 2});
  const OperatorCommand command = signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5);
  EXPECT_EQ(verifier.verify(command, kNow + 10'000'000'000), CommandVerdict::kExpired);
  EXPECT_EQ(verifier.verify(command, kNow - 4'000'000'000), CommandVerdict::kExpired);  // 3 s in the future
}

TEST(CommandAuthTest, RefusesUnknownModeName) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  EXPECT_EQ(verifier.verify(signed_command(key_of(1), hitch_msg_COMMAND_REQUEST_MODE, 5, "TURBO"), kNow),
            CommandVerdict::kOutOfRange);
  EXPECT_EQ(verifier.verify(signed_command(key_of(1), hitch_msg_COMMAND_REQUEST_MODE, 6, "DECENTRALIZED"), kNow),
            CommandVerdict::kAccepted);
}

TEST(CommandAuthTest, RefusesUnknownKind) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  OperatorCommand command = signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5);
  const std::uint32_t bogus = 17;  // as a hostile sender would put it on the wire
  std::memcpy(&command.kind, &bogus, sizeof(bogus));
  sign_command(key_of(1), command);
  EXPECT_EQ(verifier.verify(command, kNow), CommandVerdict::kOutOfRange);
  EXPECT_STREQ(kind_name(raw_kind(command)), "unknown");
}

TEST(CommandAuthTest, RefusesUnterminatedOperatorId) {
  CommandVerifier verifier(key_of(1), CommandPolicy{});
  OperatorCommand command = signed_command(key_of(1), hitch_msg_COMMAND_STOP, 5);
  std::memset(command.operator_id, 'x', sizeof(command.operator_id));
  EXPECT_EQ(verifier.verify(command, kNow), CommandVerdict::kOutOfRange);
}

TEST(CommandAuthTest, ModeNamesAreTheSupervisorModes) {
  EXPECT_TRUE(is_requestable_mode("COOPERATIVE"));
  EXPECT_TRUE(is_requestable_mode("SAFE_STOP"));
  EXPECT_FALSE(is_requestable_mode("cooperative"));
}

}  // namespace
}  // namespace hitch::operator_io
