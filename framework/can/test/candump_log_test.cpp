#include "framework/can/candump_log.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/allocation_counter.hpp"

namespace hitch::can {
namespace {

std::string temp_path(const char* name) { return "/tmp/hitch-candump-" + std::to_string(::getpid()) + "-" + name; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Lines as can-utils' candump -L writes them (lib.c snprintf_canframe): SFF, empty, remote
// with and without dlc, EFF, an error frame, 8 bytes with len8_dlc.
constexpr const char* kCandumpSample =
    "(1700000000.123456) can0 100#0102030405060708\n"
    "(1700000000.223456) can0 7FF#\n"
    "(1700000000.323456) can0 123#R\n"
    "(1700000000.423456) can0 123#R4\n"
    "(1700000001.000001) can0 12345678#AABB\n"
    "(1700000001.500000) can0 20000040#0000000000000000\n"
    "(0000000012.000009) vcan1 130#DEADBEEFCAFEF00D_C\n";

TEST(CandumpLogTest, ParsesEveryFieldOfALine) {
  CandumpRecord record;
  ASSERT_EQ(parse_candump_line("(1700000000.123456) can0 120#F32E01", record), CandumpParseStatus::kOk);
  EXPECT_EQ(record.timestamp_s, 1700000000u);
  EXPECT_EQ(record.timestamp_us, 123456u);
  EXPECT_STREQ(record.interface_name, "can0");
  EXPECT_EQ(record.frame.can_id, 0x120u);
  ASSERT_EQ(record.frame.len, 3);
  EXPECT_EQ(record.frame.data[0], 0xF3);
  EXPECT_EQ(record.frame.data[2], 0x01);
}

TEST(CandumpLogTest, ReadsExtendedRemoteAndErrorFrames) {
  CandumpRecord record;
  ASSERT_EQ(parse_candump_line("(1.000000) can0 12345678#AABB", record), CandumpParseStatus::kOk);
  EXPECT_EQ(record.frame.can_id, 0x12345678u | CAN_EFF_FLAG);
  ASSERT_EQ(parse_candump_line("(1.000000) can0 123#R4", record), CandumpParseStatus::kOk);
  EXPECT_EQ(record.frame.can_id, 0x123u | CAN_RTR_FLAG);
  EXPECT_EQ(record.frame.len, 4);
  ASSERT_EQ(parse_candump_line("(1.000000) can0 20000040#0000000000000000", record), CandumpParseStatus::kOk);
  EXPECT_EQ(record.frame.can_id, CAN_ERR_FLAG | 0x40u);
}

TEST(CandumpLogTest, AcceptsPaddedInterfaceAndByteSeparators) {
  CandumpRecord record;
  ASSERT_EQ(parse_candump_line("(1.000000)  can0 100#11.22.33", record), CandumpParseStatus::kOk);
  EXPECT_STREQ(record.interface_name, "can0");
  EXPECT_EQ(record.frame.len, 3);
  EXPECT_EQ(record.frame.data[2], 0x33);
}

TEST(CandumpLogTest, RefusesMalformedLinesWithReason) {
  CandumpRecord record;
  EXPECT_EQ(parse_candump_line("", record), CandumpParseStatus::kBlank);
  EXPECT_EQ(parse_candump_line("1.000000 can0 100#00", record), CandumpParseStatus::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(1.00000) can0 100#00", record), CandumpParseStatus::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(1.000000)can0 100#00", record), CandumpParseStatus::kBadInterface);
  EXPECT_EQ(parse_candump_line("(1.000000) averyveryverylongname 100#00", record), CandumpParseStatus::kBadInterface);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 800#00", record), CandumpParseStatus::kBadId);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 1234#00", record), CandumpParseStatus::kBadId);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100#0", record), CandumpParseStatus::kBadData);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100#000000000000000000", record), CandumpParseStatus::kBadData);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100#R9", record), CandumpParseStatus::kBadData);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100#0011_8", record), CandumpParseStatus::kBadData);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100##1DEADBEEF", record), CandumpParseStatus::kCanFdUnsupported);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100#00 x", record), CandumpParseStatus::kTrailingCharacters);
  EXPECT_EQ(parse_candump_line("(1.000000) can0 100#00\r", record), CandumpParseStatus::kTrailingCharacters);
}

TEST(CandumpLogTest, CandumpSampleRoundTripsByteForByte) {
  const std::string in_path = temp_path("sample.log");
  const std::string out_path = temp_path("copy.log");
  { std::ofstream(in_path) << kCandumpSample; }
  CandumpReader reader;
  CandumpWriter writer;
  std::string error;
  ASSERT_TRUE(reader.open(in_path, error)) << error;
  ASSERT_TRUE(writer.open(out_path, error)) << error;
  CandumpRecord record;
  int records = 0;
  while (reader.next(record) == CandumpReader::Next::kRecord) {
    ASSERT_TRUE(writer.write(record));
    ++records;
  }
  writer.close();
  EXPECT_EQ(records, 7);
  EXPECT_EQ(read_all(out_path), kCandumpSample);
  std::remove(in_path.c_str());
  std::remove(out_path.c_str());
}

TEST(CandumpLogTest, ReaderReportsBadLinesWithLineNumbers) {
  const std::string path = temp_path("bad.log");
  { std::ofstream(path) << "(1.000000) can0 100#00\n\n(1.000000) can0 100#0\n" << std::string(600, 'x') << "\n(2.000000) can0 101#\n"; }
  CandumpReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(path, error)) << error;
  CandumpRecord record;
  ASSERT_EQ(reader.next(record), CandumpReader::Next::kRecord);
  ASSERT_EQ(reader.next(record), CandumpReader::Next::kBadLine);
  EXPECT_EQ(reader.line_number(), 3u);
  EXPECT_EQ(reader.status(), CandumpParseStatus::kBadData);
  ASSERT_EQ(reader.next(record), CandumpReader::Next::kBadLine);
  EXPECT_EQ(reader.line_number(), 4u);
  EXPECT_EQ(reader.status(), CandumpParseStatus::kLineTooLong);
  ASSERT_EQ(reader.next(record), CandumpReader::Next::kRecord);
  EXPECT_EQ(record.frame.can_id, 0x101u);
  EXPECT_EQ(reader.line_number(), 5u);
  EXPECT_EQ(reader.next(record), CandumpReader::Next::kEnd);
  std::remove(path.c_str());
}

TEST(CandumpLogTest, FormatAndParseDoNotAllocate) {
  CandumpRecord record;
  char line[kCandumpMaxLineLength];
  hitch::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    (void)parse_candump_line("(1700000000.123456) can0 100#0102030405060708", record);
    (void)format_candump_line(record, line);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(CandumpLogTest, Log2AscReadsHitchLogs) {
  if (std::system("command -v log2asc >/dev/null 2>&1") != 0) GTEST_SKIP() << "can-utils' log2asc is not installed";
  const std::string log_path = temp_path("hitch.log");
  const std::string asc_path = temp_path("hitch.asc");
  CandumpWriter writer;
  std::string error;
  ASSERT_TRUE(writer.open(log_path, error)) << error;
  CandumpRecord record;
  std::snprintf(record.interface_name, sizeof(record.interface_name), "can0");
  record.timestamp_s = 1700000000;
  record.timestamp_us = 0;
  record.frame.can_id = 0x120;
  record.frame.len = 4;
  record.frame.data[0] = 0xF3;
  record.frame.data[1] = 0x2E;
  record.frame.data[2] = 0x10;
  record.frame.data[3] = 0x27;
  ASSERT_TRUE(writer.write(record));
  record.timestamp_us = 250000;
  record.frame.can_id = 0x1ABCDEF0 | CAN_EFF_FLAG;
  record.frame.len = 1;
  ASSERT_TRUE(writer.write(record));
  writer.close();
  const std::string command = "log2asc -I " + log_path + " -O " + asc_path + " can0";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string asc = read_all(asc_path);
  EXPECT_NE(asc.find("   0.000000 1  120             Rx   d 4 F3 2E 10 27"), std::string::npos) << asc;
  EXPECT_NE(asc.find("   0.250000 1  1ABCDEF0x       Rx   d 1 F3"), std::string::npos) << asc;
  std::remove(log_path.c_str());
  std::remove(asc_path.c_str());
}

}  // namespace
}  // namespace hitch::can
