#include "components/can_bus/candump_decoder.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"

namespace hitch::can_bus {
namespace {

class CandumpDecoderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* root = std::getenv("HITCH_SOURCE_DIR");
    std::string error;
    ASSERT_TRUE(load_dbc_file(std::string(root != nullptr ? root : ".") + "/schemas/hitch.dbc", db_, error)) << error;
    path_ = "/tmp/hitch-can-decode-" + std::to_string(::getpid()) + ".log";
  }
  void TearDown() override { std::remove(path_.c_str()); }

  std::string hitch_line(std::uint32_t usec, std::uint8_t counter, double angle_rad) const {
    const std::array<double, 4> values{0, 0, 1, angle_rad};
    can_frame frame{};
    EXPECT_EQ(encode_message(*db_.find(std::string_view("HitchAngle")), values, counter, frame), EncodeStatus::kOk);
    hitch::can::CandumpRecord record;
    record.timestamp_s = 1700000000;
    record.timestamp_us = usec;
    std::snprintf(record.interface_name, sizeof(record.interface_name), "can0");
    record.frame = frame;
    char line[hitch::can::kCandumpMaxLineLength];
    return std::string(line, hitch::can::format_candump_line(record, line));
  }

  std::vector<nlohmann::json> decode(const std::string& log, CandumpDecodeSummary& summary, std::string& diagnostics) {
    { std::ofstream(path_) << log; }
    hitch::can::CandumpReader reader;
    std::string error;
    EXPECT_TRUE(reader.open(path_, error)) << error;
    std::ostringstream out;
    std::ostringstream diag;
    summary = decode_candump_log(reader, db_, 100'000'000, out, diag);
    diagnostics = diag.str();
    std::vector<nlohmann::json> lines;
    std::istringstream in(out.str());
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
  }

  CanDatabase db_;
  std::string path_;
};

TEST_F(CandumpDecoderTest, PrintsSignalsAndVerdictsPerFrame) {
  std::string corrupted = hitch_line(40000, 2, 0.2);
  corrupted[corrupted.size() - 1] = corrupted.back() == '0' ? '1' : '0';  // flip a payload bit
  const std::string log = hitch_line(0, 0, 0.1234) + "\n" + hitch_line(20000, 1, 0.125) + "\n" + corrupted + "\n" +
                          hitch_line(60000, 1, 0.13) + "\n" + hitch_line(80000, 5, 0.14) + "\n" +
                          "(1700000000.090000) can0 555#00\n" + "(1700000000.095000) can0 20000040#0000000000000000\n" +
                          "(1700000000.096000) can0 120#0\n" + hitch_line(500000, 6, 0.15) + "\n";
  CandumpDecodeSummary summary;
  std::string diagnostics;
  const auto lines = decode(log, summary, diagnostics);
  ASSERT_EQ(lines.size(), 8u);
  EXPECT_EQ(lines[0]["message"], "HitchAngle");
  EXPECT_EQ(lines[0]["id"], "0x120");
  EXPECT_EQ(lines[0]["counter"], "first");
  EXPECT_EQ(lines[0]["checksum"], "ok");
  EXPECT_EQ(lines[0]["verdict"], "accepted");
  EXPECT_NEAR(lines[0]["signals"]["HitchAngle"].get<double>(), 0.1234, 1e-12);
  EXPECT_NEAR(lines[0]["t"].get<double>(), 1700000000.0, 1e-3);
  EXPECT_EQ(lines[1]["counter"], "ok");
  EXPECT_NEAR(lines[1]["age_s"].get<double>(), 0.02, 1e-12);
  EXPECT_EQ(lines[2]["checksum"], "mismatch");
  EXPECT_EQ(lines[2]["verdict"], "bad_checksum");
  EXPECT_EQ(lines[3]["counter"], "repeat");
  EXPECT_EQ(lines[4]["counter"], "skip");
  EXPECT_EQ(lines[4]["verdict"], "accepted");
  EXPECT_TRUE(lines[5]["message"].is_null());
  EXPECT_EQ(lines[5]["verdict"], "unknown_id");
  EXPECT_EQ(lines[6]["verdict"], "error_frame");
  EXPECT_EQ(lines[6]["error"][0], "bus_off");
  EXPECT_EQ(lines[7]["stale"], true);        // 420 ms after the last valid frame, timeout 100 ms
  EXPECT_EQ(lines[7]["counter"], "first");   // resynchronised after the timeout
  EXPECT_EQ(summary.faults["bad_checksum"], 1u);
  EXPECT_EQ(summary.faults["counter_repeat"], 1u);
  EXPECT_EQ(summary.faults["counter_skip"], 1u);
  EXPECT_EQ(summary.faults["unknown_id"], 1u);
  EXPECT_EQ(summary.faults["timeout"], 1u);
  EXPECT_EQ(summary.bad_lines["bad_data"], 1u);
  EXPECT_EQ(summary.first_bad_line, 8u);
  EXPECT_NE(diagnostics.find("line 8: bad_data"), std::string::npos) << diagnostics;
}

}  // namespace
}  // namespace hitch::can_bus
