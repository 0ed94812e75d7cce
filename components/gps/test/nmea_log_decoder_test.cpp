#include "components/gps/nmea_log_decoder.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

namespace hitch::gps {
namespace {

std::vector<nlohmann::json> decode(const std::string& log, NmeaLogSummary* summary_out = nullptr) {
  std::istringstream in(log);
  std::ostringstream out;
  const NmeaLogSummary summary = decode_nmea_log(in, out);
  if (summary_out != nullptr) *summary_out = summary;
  std::vector<nlohmann::json> records;
  std::istringstream lines(out.str());
  for (std::string line; std::getline(lines, line);) records.push_back(nlohmann::json::parse(line));
  return records;
}

TEST(NmeaLogDecoderTest, GgaRecordCarriesPositionFixAndDop) {
  const auto records =
      decode("$GNGGA,133859.80,4134.50180205,N,09345.03586649,W,4,19,0.7,280.827,M,-31.442,M,5.8,0002*6D\r\n");
  ASSERT_EQ(records.size(), 1U);
  const auto& gga = records[0];
  EXPECT_EQ(gga["type"], "GGA");
  EXPECT_EQ(gga["talker"], "GN");
  EXPECT_EQ(gga["time"], "13:38:59.800");
  EXPECT_NEAR(gga["lat"].get<double>(), 41.0 + 34.50180205 / 60.0, 1e-13);
  EXPECT_NEAR(gga["lon"].get<double>(), -(93.0 + 45.03586649 / 60.0), 1e-13);
  EXPECT_DOUBLE_EQ(gga["alt_m"].get<double>(), 280.827);
  EXPECT_EQ(gga["fix_quality"], 4);
  EXPECT_EQ(gga["sats"], 19);
  EXPECT_DOUBLE_EQ(gga["hdop"].get<double>(), 0.7);
  EXPECT_FALSE(gga.contains("speed_mps"));
}

TEST(NmeaLogDecoderTest, RmcRecordCarriesSpeedTrackAndDate) {
  const auto records = decode("$GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,124.888,180320,11.5985,E,D*3F\n");
  ASSERT_EQ(records.size(), 1U);
  const auto& rmc = records[0];
  EXPECT_EQ(rmc["type"], "RMC");
  EXPECT_EQ(rmc["date"], "2020-03-18");
  EXPECT_DOUBLE_EQ(rmc["speed_mps"].get<double>(), 0.148 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(rmc["track_deg"].get<double>(), 124.888);
  EXPECT_EQ(rmc["valid"], true);
  EXPECT_FALSE(rmc.contains("alt_m"));
}

TEST(NmeaLogDecoderTest, OmitsFieldsTheSentenceLeftEmpty) {
  const auto records = decode("$GNVTG,,T,,M,0.013,N,0.024,K,D*3C\n");
  ASSERT_EQ(records.size(), 1U);
  EXPECT_FALSE(records[0].contains("track_deg"));
  EXPECT_TRUE(records[0].contains("speed_mps"));
  EXPECT_FALSE(records[0].contains("time"));
}

TEST(NmeaLogDecoderTest, CountsRejectedLinesByReasonAndCommentsApart) {
  NmeaLogSummary summary;
  const auto records = decode(
      "# header\n"
      "\n"
      "$GPHDT,274.07,T*03\n"
      "$GPHDT,274.07,T*04\n"
      "$GPHDT,274.07,T\n"
      "$GPTXT,01,01,02,ANTSTATUS=OK*3B\n"
      "GPHDT,274.07,T*03\n",
      &summary);
  EXPECT_EQ(records.size(), 1U);
  EXPECT_EQ(summary.lines, 7U);
  EXPECT_EQ(summary.comment_or_blank, 2U);
  EXPECT_EQ(summary.accepted, 1U);
  EXPECT_EQ(summary.rejected_for(NmeaStatus::kBadChecksum), 1U);
  EXPECT_EQ(summary.rejected_for(NmeaStatus::kMissingChecksum), 1U);
  EXPECT_EQ(summary.rejected_for(NmeaStatus::kUnknownSentence), 1U);
  EXPECT_EQ(summary.rejected_for(NmeaStatus::kNoStartDelimiter), 1U);
  EXPECT_EQ(summary.rejected_total(), 4U);
}

TEST(NmeaLogDecoderTest, SummaryListsEveryReasonEvenWhenZero) {
  NmeaLogSummary summary;
  summary.lines = 3;
  summary.accepted = 2;
  summary.rejected[static_cast<std::size_t>(NmeaStatus::kTruncated)] = 1;
  std::ostringstream out;
  print_summary(summary, out);
  EXPECT_EQ(out.str(),
            "3 lines: 2 accepted, 1 rejected, 0 comment or blank\n"
            "  bad checksum: 0\n  missing checksum: 0\n  unknown sentence: 0\n  malformed field: 0\n"
            "  too long: 0\n  non-ASCII: 0\n  truncated: 1\n  no start delimiter: 0\n"
            "  valid, not decoded (!): 0\n"
            "  warning doubled start delimiter: 0\n  warning non-GNSS talker: 0\n  warning bad date: 0\n"
            "  warning missing fix quality: 0\n  warning missing trailing fields: 0\n  warning missing unit: 0\n");
}

}  // namespace
}  // namespace hitch::gps
