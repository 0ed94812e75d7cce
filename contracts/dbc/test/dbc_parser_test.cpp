#include "contracts/dbc/dbc_parser.hpp"

#include <gtest/gtest.h>

#include <string>

namespace hitch::can_bus {
namespace {

constexpr const char* kHeader =
    "VERSION \"test\"\n"
    "\n"
    "NS_ :\n"
    "    CM_\n"
    "    BA_\n"
    "\n"
    "BS_:\n"
    "\n"
    "BU_: CTRL SENSOR\n"
    "\n";

DbcParseResult parse(const std::string& body, CanDatabase& db) { return parse_dbc(std::string(kHeader) + body, db); }

// Line of the body's first line in the parsed text.
constexpr std::size_t kBodyLine = 11;

TEST(DbcParserTest, ParsesMessagesSignalsAndAttributes) {
  CanDatabase db;
  const DbcParseResult result = parse(
      "BO_ 288 HitchAngle: 4 SENSOR\n"
      " SG_ Checksum : 0|8@1+ (1,0) [0|255] \"\" CTRL\n"
      " SG_ AliveCounter : 8|4@1+ (1,0) [0|15] \"\" CTRL\n"
      " SG_ HitchAngle : 16|16@1- (0.0001,0) [-1.5708|1.5708] \"rad\" CTRL\n"
      "\n"
      "BO_ 304 Speeds: 8 SENSOR\n"
      " SG_ Left : 23|16@0- (0.001,-1.5) [-10|10] \"m/s\" CTRL,SENSOR\n"
      "CM_ SG_ 288 HitchAngle \"beta at RJ1,\nspanning two lines\";\n"
      "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 10000;\n"
      "BA_ \"GenMsgCycleTime\" BO_ 288 20;\n"
      "BA_ \"HitchTimeoutMs\" BO_ 288 100;\n"
      "BA_ \"BusType\" \"CAN\";\n"
      "VAL_ 304 Left 0 \"zero\" ;\n",
      db);
  ASSERT_TRUE(result.ok) << result.line << ": " << result.message;
  EXPECT_EQ(db.version, "test");
  ASSERT_EQ(db.nodes.size(), 2u);
  ASSERT_EQ(db.messages.size(), 2u);
  const MessageDef* hitch = db.find(288);
  ASSERT_NE(hitch, nullptr);
  EXPECT_EQ(hitch->name, "HitchAngle");
  EXPECT_EQ(hitch->dlc, 4);
  EXPECT_EQ(hitch->sender, "SENSOR");
  EXPECT_EQ(hitch->checksum_index, 0);
  EXPECT_EQ(hitch->counter_index, 1);
  EXPECT_EQ(hitch->cycle_time_ms, 20u);
  EXPECT_EQ(hitch->timeout_ms, 100u);
  const SignalDef& angle = hitch->signals[2];
  EXPECT_EQ(angle.start_bit, 16);
  EXPECT_EQ(angle.length, 16);
  EXPECT_TRUE(angle.is_signed);
  EXPECT_EQ(angle.byte_order, ByteOrder::kIntel);
  EXPECT_DOUBLE_EQ(angle.scale, 0.0001);
  EXPECT_DOUBLE_EQ(angle.minimum, -1.5708);
  EXPECT_EQ(angle.unit, "rad");
  EXPECT_EQ(angle.comment, "beta at RJ1,\nspanning two lines");
  const SignalDef& left = db.find(304)->signals[0];
  EXPECT_EQ(left.byte_order, ByteOrder::kMotorola);
  EXPECT_DOUBLE_EQ(left.offset, -1.5);
  EXPECT_EQ(left.receivers.size(), 2u);
  EXPECT_EQ(db.find(305), nullptr);
  EXPECT_EQ(db.find(0x7FF + 1), nullptr);
}

struct Refusal {
  const char* name;
  const char* body;
  std::size_t line;  // relative to the body's first line
  const char* message_part;
};

class DbcParserRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(DbcParserRefusalTest, RefusesWithLineAndReason) {
  CanDatabase db;
  const DbcParseResult result = parse(GetParam().body, db);
  ASSERT_FALSE(result.ok);
  EXPECT_EQ(result.line, kBodyLine + GetParam().line) << result.message;
  EXPECT_NE(result.message.find(GetParam().message_part), std::string::npos) << result.message;
  EXPECT_TRUE(db.messages.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, DbcParserRefusalTest,
    ::testing::Values(
        Refusal{"UnknownKeyword", "FOO_ 1 2\n", 0, "unknown keyword 'FOO_'"},
        Refusal{"IdBeyond11Bits", "BO_ 2048 Big: 8 CTRL\n", 0, "not an 11-bit id"},
        Refusal{"ExtendedId", "BO_ 2147483904 Ext: 8 CTRL\n", 0, "not an 11-bit id"},
        Refusal{"DlcAbove8", "BO_ 1 A: 9 CTRL\n", 0, "DLC 9 is more than 8"},
        Refusal{"UndeclaredSender", "BO_ 1 A: 8 NOBODY\n", 0, "sender 'NOBODY' is not in BU_"},
        Refusal{"DuplicateId", "BO_ 1 A: 8 CTRL\nBO_ 1 B: 8 CTRL\n", 1, "defined twice"},
        Refusal{"IntelSignalBeyondPayload", "BO_ 1 A: 2 CTRL\n SG_ S : 8|9@1+ (1,0) [0|0] \"\" CTRL\n", 1, "does not fit"},
        Refusal{"MotorolaSignalBeyondPayload", "BO_ 1 A: 2 CTRL\n SG_ S : 15|16@0+ (1,0) [0|0] \"\" CTRL\n", 1, "does not fit"},
        Refusal{"MotorolaStartBeyondPayload", "BO_ 1 A: 1 CTRL\n SG_ S : 0|8@0+ (1,0) [0|0] \"\" CTRL\n", 1, "does not fit"},
        Refusal{"IntelStartThatWrapsPastTheWord", "BO_ 1 A: 4 CTRL\n SG_ S : 18446744073709551612|8@1+ (1,0) [0|0] \"\" CTRL\n", 1, "does not fit"},
        Refusal{"OverlappingSignals", "BO_ 1 A: 4 CTRL\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" CTRL\n SG_ T : 4|8@1+ (1,0) [0|0] \"\" CTRL\n", 2,
                "overlaps signal S"},
        Refusal{"Multiplexed", "BO_ 1 A: 4 CTRL\n SG_ S M : 0|8@1+ (1,0) [0|0] \"\" CTRL\n", 1, "multiplexed"},
        Refusal{"BadByteOrder", "BO_ 1 A: 4 CTRL\n SG_ S : 0|8@2+ (1,0) [0|0] \"\" CTRL\n", 1, "byte order"},
        Refusal{"ZeroScale", "BO_ 1 A: 4 CTRL\n SG_ S : 0|8@1+ (0,0) [0|0] \"\" CTRL\n", 1, "scale must not be 0"},
        Refusal{"MinimumAboveMaximum", "BO_ 1 A: 4 CTRL\n SG_ S : 0|8@1+ (1,0) [5|1] \"\" CTRL\n", 1, "minimum is above maximum"},
        Refusal{"UndeclaredReceiver", "BO_ 1 A: 4 CTRL\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" GHOST\n", 1, "receiver 'GHOST'"},
        Refusal{"BadNumber", "BO_ 1 A: 4 CTRL\n SG_ S : 0|8@1+ (1,x) [0|1] \"\" CTRL\n", 1, "expected a number"},
        Refusal{"BadChecksumShape", "BO_ 1 A: 4 CTRL\n SG_ Checksum : 0|4@1+ (1,0) [0|15] \"\" CTRL\n", 1, "Checksum must be"},
        Refusal{"BadCounterShape", "BO_ 1 A: 4 CTRL\n SG_ AliveCounter : 0|8@1+ (1,0) [0|15] \"\" CTRL\n", 1, "AliveCounter must be"},
        Refusal{"SignalBeforeMessage", " SG_ S : 0|8@1+ (1,0) [0|1] \"\" CTRL\n", 0, "SG_ before any BO_"},
        Refusal{"CommentForUnknownMessage", "CM_ BO_ 5 \"no such message\";\n", 0, "message id 5 is not defined"},
        Refusal{"UnclosedString", "CM_ \"never closed;\n\n", 0, "string is not closed"},
        Refusal{"UnclosedStatement", "BA_DEF_ BO_ \"X\" INT 0 1\n", 0, "not closed by ';'"},
        Refusal{"FloatSignal", "SIG_VALTYPE_ 1 S : 1;\n", 0, "float signals"},
        Refusal{"NegativeTimeout", "BO_ 1 A: 4 CTRL\nBA_ \"HitchTimeoutMs\" BO_ 1 -5;\n", 1, "whole milliseconds"}),
    [](const ::testing::TestParamInfo<Refusal>& param_info) { return std::string(param_info.param.name); });

TEST(DbcParserTest, LoadReportsPathAndLine) {
  CanDatabase db;
  std::string error;
  EXPECT_FALSE(load_dbc_file("/nonexistent/hitch.dbc", db, error));
  EXPECT_NE(error.find("/nonexistent/hitch.dbc: cannot open"), std::string::npos) << error;
}

TEST(DbcParserTest, EmptyTextIsAnEmptyDatabase) {
  CanDatabase db;
  EXPECT_TRUE(parse_dbc("", db).ok);
  EXPECT_TRUE(db.messages.empty());
}

}  // namespace
}  // namespace hitch::can_bus
