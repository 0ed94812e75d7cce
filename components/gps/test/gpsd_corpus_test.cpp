// hitch's decoding against GPSD's, on GPSD's own regression logs (../shared/corpus/nmea).
//
// Each `.log.chk` repeats the log's sentences, each followed by the JSON GPSD reported after
// reading it. GPSD merges the sentences of one epoch and reports a TPV when a cycle completes,
// so a GGA is not always followed by its own TPV (the Trimble log: GGA -> SKY, then RMC ->
// TPV of the same epoch). The match rule is therefore: the GPSD record of a GGA or RMC
// sentence S is the first TPV carrying lat/lon after S and before the next sentence of S's
// type. If that TPV has a time, its time of day must equal S's (no merging across epochs is
// accepted). Every sentence hitch reports a position from (GGA, RMC, GNS, GLL: see
// reported_position) must find its record, and agree to 1e-9 degree: GPSD prints 9 decimals,
// so its rounding contributes at most 5e-10. And every TPV with a position must follow at least
// one such sentence: the share that does is the agreement printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "components/gps/nmea_log_decoder.hpp"
#include "components/gps/nmea_parser.hpp"

namespace hitch::gps {
namespace {

namespace fs = std::filesystem;
constexpr double kAgreement_deg = 1e-9;

std::optional<fs::path> corpus_dir() {
  const char* source_dir = std::getenv("HITCH_SOURCE_DIR");
  if (source_dir == nullptr) return std::nullopt;
  const fs::path dir = fs::path(source_dir) / ".." / "shared" / "corpus" / "nmea";
  if (!fs::is_directory(dir)) return std::nullopt;
  return dir;
}

std::vector<fs::path> files_ending(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct PendingSentence {
  std::string type;
  std::string time;  // hh:mm:ss.sss
  double lat_deg;
  double lon_deg;
  std::size_t line_number;
};

struct CheckCounts {
  std::size_t positions_compared = 0;   // hitch positions matched to a gpsd TPV
  std::size_t hitch_positions = 0;      // sentences hitch reports a position from
  std::size_t gpsd_positions = 0;       // gpsd TPVs with a position
  std::size_t gpsd_positions_found = 0; // of those, the ones hitch reported too
};

std::string time_of_day(const std::optional<UtcTime>& time) {
  if (!time) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%02u:%02u:%02u.%03u", time->hour, time->minute, time->second,
                static_cast<unsigned>(time->nanosecond / 1'000'000));
  return text;
}

std::optional<UtcTime> sentence_time(const Sentence& s) {
  return std::visit([](const auto& data) -> std::optional<UtcTime> {
    if constexpr (requires { data.time; }) {
      return data.time;
    } else {
      return std::nullopt;
    }
  }, s.data);
}

// Both directions: every position hitch reports (reported_position) must be gpsd's, and every
// position gpsd reports must be one hitch reported from a sentence since gpsd's previous TPV.
void check_against_gpsd(const fs::path& chk, CheckCounts& counts) {
  std::ifstream in(chk);
  ASSERT_TRUE(in) << chk;
  std::vector<PendingSentence> pending;
  std::size_t line_number = 0;
  Sentence sentence;
  std::string last_fix_key;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    if (line.front() == '$' || line.front() == '!') {
      const NmeaParseResult result = parse_nmea_sentence(line, sentence);
      if (!result.ok()) continue;
      const auto position = reported_position(sentence);
      if (!position) continue;
      const std::string type(sentence_code(sentence.type));
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->type == type) {
          ADD_FAILURE() << chk.filename() << ":" << it->line_number << " " << it->type << " has no GPSD TPV before line "
                        << line_number;
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
      pending.push_back({type, time_of_day(sentence_time(sentence)), position->lat_deg, position->lon_deg, line_number});
      ++counts.hitch_positions;
      continue;
    }
    const nlohmann::json gpsd = nlohmann::json::parse(line);
    if (gpsd["class"] != "TPV" || !gpsd.contains("lat") || !gpsd.contains("lon")) continue;
    // gpsd repeats the epoch's TPV after each GSA of it: one position, reported again.
    const std::string fix_key = gpsd.value("time", "") + gpsd["lat"].dump() + gpsd["lon"].dump();
    const bool repeat = fix_key == last_fix_key;
    last_fix_key = fix_key;
    if (repeat && pending.empty()) continue;
    ++counts.gpsd_positions;
    if (!pending.empty()) {
      ++counts.gpsd_positions_found;
    } else {
      ADD_FAILURE() << chk.filename() << ":" << line_number << " gpsd reports a position hitch does not";
    }
    for (const PendingSentence& s : pending) {
      if (gpsd.contains("time") && !s.time.empty()) {
        const std::string iso = gpsd["time"].get<std::string>();  // 2020-03-18T13:28:19.600Z
        const std::string gpsd_time = iso.substr(iso.find('T') + 1, iso.size() - iso.find('T') - 2);
        EXPECT_EQ(gpsd_time, s.time) << chk.filename() << ":" << s.line_number << " matched the TPV at line "
                                     << line_number << " of another epoch";
      }
      EXPECT_NEAR(s.lat_deg, gpsd["lat"].get<double>(), kAgreement_deg)
          << chk.filename() << ":" << s.line_number << " " << s.type << " vs TPV at line " << line_number;
      EXPECT_NEAR(s.lon_deg, gpsd["lon"].get<double>(), kAgreement_deg)
          << chk.filename() << ":" << s.line_number << " " << s.type << " vs TPV at line " << line_number;
      ++counts.positions_compared;
    }
    pending.clear();
  }
  for (const PendingSentence& s : pending) {
    ADD_FAILURE() << chk.filename() << ":" << s.line_number << " " << s.type << " has no GPSD TPV";
  }
}

TEST(GpsdCorpusTest, EveryPositionAgreesWithGpsdToOneNanodegreeBothWays) {
  const auto dir = corpus_dir();
  if (!dir) GTEST_SKIP() << "no GPSD corpus at $HITCH_SOURCE_DIR/../shared/corpus/nmea (a clone without ../shared)";
  const auto chk_files = files_ending(*dir, ".log.chk");
  ASSERT_FALSE(chk_files.empty()) << *dir;
  CheckCounts total;
  for (const fs::path& chk : chk_files) {
    CheckCounts counts;
    check_against_gpsd(chk, counts);
    EXPECT_GT(counts.hitch_positions, 0U) << chk.filename();
    EXPECT_EQ(counts.positions_compared, counts.hitch_positions) << chk.filename();
    std::printf("%s: hitch reports %zu of gpsd's %zu positions; %zu of hitch's %zu agree with gpsd to 1e-9 deg\n",
                chk.filename().c_str(), counts.gpsd_positions_found, counts.gpsd_positions, counts.positions_compared,
                counts.hitch_positions);
    total.gpsd_positions += counts.gpsd_positions;
    total.gpsd_positions_found += counts.gpsd_positions_found;
  }
  ASSERT_GT(total.gpsd_positions, 0U);
  const double agreement = 100.0 * static_cast<double>(total.gpsd_positions_found) / static_cast<double>(total.gpsd_positions);
  std::printf("agreement with gpsd: %zu of %zu positions (%.2f %%)\n", total.gpsd_positions_found, total.gpsd_positions,
              agreement);
  EXPECT_GE(agreement, 99.5);
}

TEST(GpsdCorpusTest, DecodingTheWholeLogEqualsDecodingEachChkSentence) {
  // Ties the per-sentence check above to `hitch gps decode FILE` on the log itself.
  const auto dir = corpus_dir();
  if (!dir) GTEST_SKIP() << "no GPSD corpus at $HITCH_SOURCE_DIR/../shared/corpus/nmea (a clone without ../shared)";
  for (const fs::path& log : files_ending(*dir, ".log")) {
    std::ifstream log_in(log);
    std::ostringstream whole;
    const NmeaLogSummary summary = decode_nmea_log(log_in, whole);
    EXPECT_GT(summary.accepted, 0U) << log.filename();

    std::ifstream chk_in(log.string() + ".chk");
    ASSERT_TRUE(chk_in) << log.filename() << ".chk";
    std::ostringstream per_sentence;
    for (std::string line; std::getline(chk_in, line);) {
      if (!line.empty() && line.front() == '$') {
        std::istringstream one(line);
        decode_nmea_log(one, per_sentence);
      }
    }
    EXPECT_EQ(whole.str(), per_sentence.str()) << log.filename();
  }
}

}  // namespace
}  // namespace hitch::gps
