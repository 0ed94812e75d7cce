// GNS feeds the fix tracker as GGA does, on real receivers' logs (../shared/corpus/nmea: a
// Trimble RTK receiver and a u-blox ZED-F9P, GPSD's regression logs). Neither sends GNS, so
// each GGA is restated as the GNS a receiver configured for GNS sends for the same epoch (the
// same field text; the quality as its mode letter, NMEA 0183 4.11): the tracker fed the GNS
// lines must report, line by line, exactly what it reports fed the GGA lines (quality,
// position, altitude, satellites, HDOP, time, age), and fed both per epoch, one fix per epoch.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "components/gps/nmea_parser.hpp"
#include "components/gps/receiver_fix.hpp"

namespace hitch::gps {
namespace gns_fix_local {  // named, not anonymous: unity builds merge this target's files

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == by) {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

std::string with_checksum(const std::string& body) {
  char suffix[4];
  std::snprintf(suffix, sizeof suffix, "*%02X", nmea_checksum(body));
  return "$" + body + suffix;
}

// GGA fields 1..14 -> GNS: time, lat, N/S, lon, E/W, mode, satellites, HDOP, altitude,
// geoid separation, DGPS age, station.
std::string gns_of_gga(const std::string& gga_body) {
  const auto f = split(gga_body, ',');
  if (f.size() < 15) return {};
  static const char* const kModes = "NADPRFEMS";  // GGA quality 0..8
  std::string mode;
  if (f[6].size() == 1 && f[6][0] >= '0' && f[6][0] <= '8') mode = std::string(1, kModes[f[6][0] - '0']);
  const std::string talker = f[0].substr(0, 2);
  return with_checksum(talker + "GNS," + f[1] + "," + f[2] + "," + f[3] + "," + f[4] + "," + f[5] + "," + mode + "," +
                       f[7] + "," + f[8] + "," + f[9] + "," + f[11] + "," + f[13] + "," + f[14]);
}

std::optional<fs::path> corpus_dir() {
  const char* source_dir = std::getenv("HITCH_SOURCE_DIR");
  if (source_dir == nullptr) return std::nullopt;
  const fs::path dir = fs::path(source_dir) / ".." / "shared" / "corpus" / "nmea";
  if (!fs::is_directory(dir)) return std::nullopt;
  return dir;
}

void expect_same(const ReceiverFixTracker& gns, const ReceiverFixTracker& gga, std::chrono::nanoseconds now,
                 const std::string& where) {
  EXPECT_EQ(gns.current_quality(), gga.current_quality()) << where;
  ASSERT_EQ(gns.last_fix().has_value(), gga.last_fix().has_value()) << where;
  if (!gga.last_fix()) return;
  const GpsFix& a = *gns.last_fix();
  const GpsFix& b = *gga.last_fix();
  EXPECT_EQ(a.lat_deg, b.lat_deg) << where;
  EXPECT_EQ(a.lon_deg, b.lon_deg) << where;
  EXPECT_EQ(a.alt_msl_m, b.alt_msl_m) << where;
  EXPECT_EQ(a.geoid_separation_m, b.geoid_separation_m) << where;
  EXPECT_EQ(a.quality, b.quality) << where;
  EXPECT_EQ(a.satellites_used, b.satellites_used) << where;
  EXPECT_EQ(a.hdop, b.hdop) << where;
  EXPECT_EQ(a.utc_time, b.utc_time) << where;
  EXPECT_EQ(gns.fix_age_s(now), gga.fix_age_s(now)) << where;
}

TEST(GnsFixCorpusTest, GnsOfEveryRealGgaFeedsTheTrackerExactlyAsTheGga) {
  const auto dir = corpus_dir();
  if (!dir) GTEST_SKIP() << "no receiver logs at $HITCH_SOURCE_DIR/../shared/corpus/nmea (a clone without ../shared)";
  int compared = 0;
  int fixes = 0;
  int rtk_fixes = 0;
  for (const auto& entry : fs::directory_iterator(*dir)) {
    if (entry.path().extension() != ".log") continue;
    std::ifstream in(entry.path());
    ReceiverFixTracker from_gga, from_gns, from_both;
    std::string line;
    int line_number = 0;
    std::chrono::nanoseconds now{0};
    while (std::getline(in, line)) {
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      Sentence gga;
      if (!parse_nmea_sentence(line, gga).ok() || gga.type != SentenceType::kGga) continue;
      const std::string where = entry.path().filename().string() + ":" + std::to_string(line_number);
      const std::size_t star = line.rfind('*');
      const std::string gns_line = gns_of_gga(line.substr(1, star - 1));
      Sentence gns;
      ASSERT_TRUE(parse_nmea_sentence(gns_line, gns).ok()) << where << ": " << gns_line;
      now += 50ms;
      from_gga.update(gga, now);
      from_gns.update(gns, now);
      from_both.update(gga, now);
      from_both.update(gns, now + 5ms);  // the second sentence of the epoch, a little later
      expect_same(from_gns, from_gga, now + 20ms, where + " (GNS alone)");
      expect_same(from_both, from_gga, now + 20ms, where + " (GGA then GNS)");
      ++compared;
      if (from_gga.current_quality() != FixQuality::kInvalid) ++fixes;
      if (from_gga.current_quality() == FixQuality::kRtkFixed) ++rtk_fixes;
    }
  }
  std::printf("GNS restated from %d real GGA sentences: %d fixes (%d RTK fixed), each the GGA's\n", compared, fixes,
              rtk_fixes);
  EXPECT_GE(compared, 100);  // 122 GGA in the Trimble log and 9 in the u-blox one
  EXPECT_GE(fixes, 100);
}

}  // namespace gns_fix_local
}  // namespace hitch::gps
