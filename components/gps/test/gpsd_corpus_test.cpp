// hitch's decoding against GPSD's, on GPSD's own regression logs (../shared/corpus/nmea).
//
// Each `.log.chk` repeats the log's sentences, each followed by the JSON GPSD reported after
// reading it. GPSD merges the sentences of one epoch and reports a TPV when a cycle completes,
// so a GGA is not always followed by its own TPV (the Trimble log: GGA -> SKY, then RMC ->
// TPV of the same epoch). The match rule is therefore: the GPSD record of a GGA or RMC
// sentence S is the first TPV carrying lat/lon after S and before the next sentence of S's
// type. If that TPV has a time, its time of day must equal S's (no merging across epochs is
// accepted). Every GGA and RMC with a position must find its record, and agree to 1e-9 degree:
// GPSD prints 9 decimals, so its rounding contributes at most 5e-10.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "components/gps/nmea_log_decoder.hpp"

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

// The JSON hitch gps decode prints for one line, or null when it refuses the line.
nlohmann::json hitch_decode(const std::string& line) {
  std::istringstream in(line);
  std::ostringstream out;
  decode_nmea_log(in, out);
  return out.str().empty() ? nlohmann::json() : nlohmann::json::parse(out.str());
}

struct PendingSentence {
  std::string type;
  std::string time;  // hh:mm:ss.sss, as hitch prints it
  double lat_deg;
  double lon_deg;
  std::size_t line_number;
};

struct CheckCounts {
  std::size_t positions_compared = 0;
  std::size_t gga_rmc_with_position = 0;
};

void check_against_gpsd(const fs::path& chk, CheckCounts& counts) {
  std::ifstream in(chk);
  ASSERT_TRUE(in) << chk;
  std::vector<PendingSentence> pending;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    if (line.front() == '$') {
      const nlohmann::json record = hitch_decode(line);
      const std::string type = record.is_null() ? "" : record["type"].get<std::string>();
      if (type != "GGA" && type != "RMC") continue;
      EXPECT_FALSE(record.is_null()) << chk.filename() << ":" << line_number << " refused by hitch: " << line;
      if (!record.contains("lat")) continue;
      if (type == "RMC" && record["valid"] != true) continue;
      if (type == "GGA" && record["fix_quality"] == 0) continue;
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->type == type) {
          ADD_FAILURE() << chk.filename() << ":" << it->line_number << " " << it->type << " has no GPSD TPV before line "
                        << line_number;
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
      pending.push_back({type, record.value("time", ""), record["lat"].get<double>(), record["lon"].get<double>(), line_number});
      ++counts.gga_rmc_with_position;
      continue;
    }
    const nlohmann::json gpsd = nlohmann::json::parse(line);
    if (gpsd["class"] != "TPV" || !gpsd.contains("lat") || !gpsd.contains("lon")) continue;
    for (const PendingSentence& sentence : pending) {
      if (gpsd.contains("time")) {
        const std::string iso = gpsd["time"].get<std::string>();  // 2020-03-18T13:28:19.600Z
        const std::string time_of_day = iso.substr(iso.find('T') + 1, iso.size() - iso.find('T') - 2);
        EXPECT_EQ(time_of_day, sentence.time) << chk.filename() << ":" << sentence.line_number << " matched the TPV at line "
                                              << line_number << " of another epoch";
      }
      EXPECT_NEAR(sentence.lat_deg, gpsd["lat"].get<double>(), kAgreement_deg)
          << chk.filename() << ":" << sentence.line_number << " " << sentence.type << " vs TPV at line " << line_number;
      EXPECT_NEAR(sentence.lon_deg, gpsd["lon"].get<double>(), kAgreement_deg)
          << chk.filename() << ":" << sentence.line_number << " " << sentence.type << " vs TPV at line " << line_number;
      ++counts.positions_compared;
    }
    pending.clear();
  }
  for (const PendingSentence& sentence : pending) {
    ADD_FAILURE() << chk.filename() << ":" << sentence.line_number << " " << sentence.type << " has no GPSD TPV";
  }
}

TEST(GpsdCorpusTest, EveryGgaAndRmcPositionAgreesWithGpsdToOneNanodegree) {
  const auto dir = corpus_dir();
  if (!dir) GTEST_SKIP() << "no GPSD corpus at $HITCH_SOURCE_DIR/../shared/corpus/nmea (a clone without ../shared)";
  const auto chk_files = files_ending(*dir, ".log.chk");
  ASSERT_FALSE(chk_files.empty()) << *dir;
  for (const fs::path& chk : chk_files) {
    CheckCounts counts;
    check_against_gpsd(chk, counts);
    EXPECT_GT(counts.gga_rmc_with_position, 0U) << chk.filename();
    EXPECT_EQ(counts.positions_compared, counts.gga_rmc_with_position) << chk.filename();
  }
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
