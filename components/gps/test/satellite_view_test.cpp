// The sky per constellation from GSV: synthetic sets in the receivers' documented formats, and
// the real u-blox ZED-F9P log of the corpus against what gpsd reports of it (its SKY records).
#include "components/gps/satellite_view.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "components/gps/nmea_parser.hpp"

namespace hitch::gps {
namespace satellite_view_local {  // named: unity builds merge this target's files

std::string with_checksum(const std::string& body) {
  char suffix[4];
  std::snprintf(suffix, sizeof suffix, "*%02X", nmea_checksum(body));
  return "$" + body + suffix;
}

void feed(SatelliteView& view, const std::string& body) {
  Sentence sentence;
  ASSERT_TRUE(parse_nmea_sentence(with_checksum(body), sentence).ok()) << body;
  view.update(sentence);
}

// NMEA 4.11 (u-blox F9, Septentrio): one set per talker and signal; GPS L1 C/A is signal 1,
// L2 CL signal 6. A satellite in both is one satellite with its best SNR.
TEST(SatelliteViewTest, CountsEachSatelliteOnceOverItsSignalsWithItsBestSnr) {
  SatelliteView view;
  feed(view, "GPGSV,2,1,05,01,25,070,31,07,13,130,23,13,48,243,,14,66,049,33,1");
  feed(view, "GPGSV,2,2,05,44,39,174,35,1");  // SBAS under GP
  feed(view, "GPGSV,1,1,02,01,25,070,37,07,13,130,18,6");
  const ConstellationSky gps = view.sky(Constellation::kGps);
  EXPECT_EQ(gps.in_view, 4);
  EXPECT_EQ(gps.with_signal, 3);  // 13 is in view without a signal
  EXPECT_EQ(gps.max_snr_dbhz, 37);
  EXPECT_DOUBLE_EQ(gps.mean_snr_dbhz, (37.0 + 23.0 + 33.0) / 3.0);
  EXPECT_EQ(view.snr_dbhz(Constellation::kGps, 1), std::optional<std::uint8_t>(37));
  EXPECT_EQ(view.snr_dbhz(Constellation::kGps, 13), std::nullopt);
  EXPECT_EQ(view.sky(Constellation::kSbas).in_view, 1);
  EXPECT_EQ(view.sky(Constellation::kGlonass).in_view, 0);
  EXPECT_EQ(view.complete_sets(), 2u);
}

TEST(SatelliteViewTest, EachTalkerIsItsConstellation) {
  SatelliteView view;
  feed(view, "GLGSV,1,1,02,69,14,237,19,78,30,090,41,1");
  feed(view, "GAGSV,1,1,03,02,45,120,40,11,30,200,38,36,10,300,,7");
  feed(view, "GBGSV,1,1,01,23,60,010,44,1");
  feed(view, "GQGSV,1,1,01,02,70,150,45,1");
  feed(view, "GIGSV,1,1,01,05,40,180,30");
  EXPECT_EQ(view.sky(Constellation::kGlonass).in_view, 2);
  EXPECT_EQ(view.sky(Constellation::kGlonass).max_snr_dbhz, 41);
  EXPECT_EQ(view.sky(Constellation::kGalileo).in_view, 3);
  EXPECT_EQ(view.sky(Constellation::kGalileo).with_signal, 2);
  EXPECT_EQ(view.sky(Constellation::kBeidou).in_view, 1);
  EXPECT_EQ(view.sky(Constellation::kQzss).in_view, 1);
  EXPECT_EQ(view.sky(Constellation::kNavic).in_view, 1);
  EXPECT_EQ(view.sky(Constellation::kGps).in_view, 0);
}

// A set is taken when its last message arrives, so the view never shows half a set; a newer
// complete set replaces the older one.
TEST(SatelliteViewTest, ASetCountsOnceCompleteAndTheNewestReplacesTheOlder) {
  SatelliteView view;
  feed(view, "GPGSV,2,1,05,01,25,070,31,07,13,130,23,13,48,243,30,14,66,049,33");
  EXPECT_EQ(view.sky(Constellation::kGps).in_view, 0);
  feed(view, "GPGSV,2,2,05,17,73,154,34");
  EXPECT_EQ(view.sky(Constellation::kGps).in_view, 5);
  feed(view, "GPGSV,1,1,02,01,25,070,31,07,13,130,23");
  EXPECT_EQ(view.sky(Constellation::kGps).in_view, 2);
  // A lost message: the set being assembled is dropped, the last complete one stays.
  feed(view, "GPGSV,3,1,09,01,25,070,31,07,13,130,23,13,48,243,30,14,66,049,33");
  feed(view, "GPGSV,3,3,09,30,41,131,36");
  EXPECT_EQ(view.sky(Constellation::kGps).in_view, 2);
  EXPECT_EQ(view.complete_sets(), 2u);
}

std::optional<std::filesystem::path> corpus_dir() {
  const char* source_dir = std::getenv("HITCH_SOURCE_DIR");
  if (source_dir == nullptr) return std::nullopt;
  const auto dir = std::filesystem::path(source_dir) / ".." / "shared" / "corpus" / "nmea";
  if (!std::filesystem::is_directory(dir)) return std::nullopt;
  return dir;
}

// gpsd's gnssid (its SKY records) as hitch's constellation.
std::optional<Constellation> from_gnssid(int gnssid) {
  switch (gnssid) {
    case 0: return Constellation::kGps;
    case 1: return Constellation::kSbas;
    case 2: return Constellation::kGalileo;
    case 3: return Constellation::kBeidou;
    case 5: return Constellation::kQzss;
    case 6: return Constellation::kGlonass;
    default: return std::nullopt;
  }
}

TEST(SatelliteViewCorpusTest, TheUbloxSkyIsGpsdsPerConstellationAndSatellite) {
  const auto dir = corpus_dir();
  if (!dir) GTEST_SKIP() << "no receiver logs at $HITCH_SOURCE_DIR/../shared/corpus/nmea (a clone without ../shared)";
  const auto chk = *dir / "ublox-f9p-hpnmea.log.chk";
  if (!std::filesystem::exists(chk)) GTEST_SKIP() << "no " << chk;
  // The .chk repeats each sentence and follows it with gpsd's reports: after each GSV set's last
  // message, gpsd's newest SKY with satellites is the sky of the sets so far.
  std::ifstream in(chk);
  SatelliteView view;
  int compared = 0;
  nlohmann::json last_sky;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("{\"class\":\"SKY\"", 0) == 0) {
      const auto sky = nlohmann::json::parse(line);
      if (sky.contains("satellites")) last_sky = sky;
      continue;
    }
    Sentence sentence;
    if (line.empty() || line[0] != '$' || !parse_nmea_sentence(line, sentence).ok()) continue;
    view.update(sentence);
  }
  ASSERT_FALSE(last_sky.is_null());
  // gpsd lists a satellite once per signal; hitch once, with its best SNR.
  std::map<Constellation, std::map<int, double>> gpsd;
  for (const auto& s : last_sky["satellites"]) {
    const auto constellation = from_gnssid(s["gnssid"].get<int>());
    ASSERT_TRUE(constellation.has_value()) << s.dump();
    double& best = gpsd[*constellation][s["PRN"].get<int>()];
    best = std::max(best, s.value("ss", 0.0));
  }
  for (const auto& [constellation, satellites] : gpsd) {
    const ConstellationSky sky = view.sky(constellation);
    EXPECT_EQ(sky.in_view, satellites.size()) << to_string(constellation);
    for (const auto& [prn, ss] : satellites) {
      EXPECT_EQ(view.snr_dbhz(constellation, static_cast<std::uint16_t>(prn)), std::optional<std::uint8_t>(ss))
          << to_string(constellation) << " " << prn;
      ++compared;
    }
  }
  std::printf("u-blox sky: GPS %d, SBAS %d, GLONASS %d in view; %d satellites' SNR as gpsd's\n",
              view.sky(Constellation::kGps).in_view, view.sky(Constellation::kSbas).in_view,
              view.sky(Constellation::kGlonass).in_view, compared);
  EXPECT_EQ(compared, 21);  // 10 GPS, 3 SBAS, 8 GLONASS
}

}  // namespace satellite_view_local
}  // namespace hitch::gps
