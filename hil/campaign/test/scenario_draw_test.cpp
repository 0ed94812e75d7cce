#include "hil/campaign/scenario_draw.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "hil/campaign/run_seed.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;

class ScenarioDrawTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hitch_campaign_draw_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "base.yaml") << "name: base\nseed: 1\nduration_s: 8\npath:\n  segments:\n    - line: {length_m: 20}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  CampaignSpec load(const std::string& text) {
    const SpecLoad loaded = load_campaign_text(text, "campaign.yaml", dir_.string());
    EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front().to_string());
    return loaded.ok() ? *loaded.spec : CampaignSpec{};
  }

  fs::path dir_;
};

constexpr const char* kRandom = R"(name: draws
base: base.yaml
runs: 200
seed: 7
faults:
  per_run: {min: 1, max: 3}
  kinds:
    - {kind: gps_dropout, at_s: [10, 120], duration_s: [0.1, 10], antenna: [tractor, trailer, both]}
    - {kind: solver_overrun, at_s: [10, 120], duration_s: [0.2, 10], extra_ms: [50, 1000], component: [tractor, trailer]}
)";

TEST(RunSeedTest, Mix64IsSplitMix64sOutputFunction) {
  // SplitMix64 started at state 0 first outputs 0xe220a8397b1dcdaf (the reference generator).
  EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL);
  SplitMix64 stream(0);
  EXPECT_EQ(stream.next(), 0xe220a8397b1dcdafULL);
}

TEST(RunSeedTest, RunSeedIsMixOfMixedCampaignSeedPlusIndexWithTopBitCleared) {
  EXPECT_EQ(run_seed(7, 3), mix64(mix64(7) + 3) & 0x7fffffffffffffffULL);
  EXPECT_NE(run_seed(7, 3), run_seed(7, 4));
  EXPECT_NE(run_seed(7, 3), run_seed(8, 3));
  EXPECT_LT(run_seed(7, 3), 1ULL << 63);
}

TEST(RunSeedTest, DrawInRangeRoundsToMillis) {
  EXPECT_EQ(draw_in_range(10.0, 120.0, 0.0), "10");
  EXPECT_EQ(draw_in_range(10.0, 120.0, 0.5), "65");
  EXPECT_EQ(draw_in_range(0.1, 10.0, 0.123456), "1.322");
}

TEST_F(ScenarioDrawTest, SameSpecAndSeedGiveTheSameScenarios) {
  const CampaignSpec spec = load(kRandom);
  const DrawOutcome first = draw_runs(spec);
  const DrawOutcome second = draw_runs(spec);
  ASSERT_EQ(first.runs.size(), 200u);
  ASSERT_EQ(second.runs.size(), 200u);
  for (std::size_t k = 0; k < first.runs.size(); ++k) {
    EXPECT_EQ(first.runs[k].scenario_yaml, second.runs[k].scenario_yaml) << "run " << k;
    EXPECT_EQ(first.runs[k].seed, run_seed(7, k));
  }
}

TEST_F(ScenarioDrawTest, AnotherSeedGivesOtherScenarios) {
  const DrawOutcome seven = draw_runs(load(kRandom));
  std::string text = kRandom;
  text.replace(text.find("seed: 7"), 7, "seed: 8");
  const DrawOutcome eight = draw_runs(load(text));
  int differing = 0;
  for (std::size_t k = 0; k < seven.runs.size(); ++k) differing += seven.runs[k].scenario_yaml != eight.runs[k].scenario_yaml;
  EXPECT_EQ(differing, 200);
}

TEST_F(ScenarioDrawTest, DrawsStayInTheirRangesAndChoicesAndKeepTheBase) {
  const DrawOutcome drawn = draw_runs(load(kRandom));
  std::map<std::string, int> kinds;
  std::set<std::string> antennas;
  std::map<std::size_t, int> counts;
  for (const auto& run : drawn.runs) {
    const YAML::Node doc = YAML::Load(run.scenario_yaml);
    EXPECT_EQ(doc["seed"].as<std::uint64_t>(), run.seed);
    EXPECT_EQ(doc["duration_s"].as<double>(), 8.0);
    EXPECT_EQ(doc["path"]["segments"][0]["line"]["length_m"].as<double>(), 20.0);
    const YAML::Node faults = doc["faults"];
    ++counts[faults.size()];
    for (const auto& fault : faults) {
      const std::string kind = fault["kind"].as<std::string>();
      ++kinds[kind];
      const double at_s = fault["at_s"].as<double>();
      EXPECT_GE(at_s, 10.0);
      EXPECT_LE(at_s, 120.0);
      EXPECT_DOUBLE_EQ(at_s, std::round(at_s * 1000.0) / 1000.0);
      if (kind == "gps_dropout") {
        antennas.insert(fault["antenna"].as<std::string>());
        EXPECT_GE(fault["duration_s"].as<double>(), 0.1);
      } else {
        EXPECT_GE(fault["extra_ms"].as<double>(), 50.0);
        EXPECT_LE(fault["extra_ms"].as<double>(), 1000.0);
        EXPECT_TRUE(fault["component"].as<std::string>() == "tractor" || fault["component"].as<std::string>() == "trailer");
      }
    }
  }
  EXPECT_EQ(counts.size(), 3u);  // 1, 2 and 3 faults all drawn
  EXPECT_EQ(counts.begin()->first, 1u);
  EXPECT_EQ(counts.rbegin()->first, 3u);
  EXPECT_GT(kinds["gps_dropout"], 100);
  EXPECT_GT(kinds["solver_overrun"], 100);
  EXPECT_EQ(antennas, (std::set<std::string>{"tractor", "trailer", "both"}));
}

TEST_F(ScenarioDrawTest, GridExpandsToTheProductOfItsAxesTimesRepeat) {
  const CampaignSpec spec = load(R"(name: overrun-sweep
base: base.yaml
repeat: 3
grid:
  fault: {kind: solver_overrun, at_s: 20, component: tractor}
  axes:
    extra_ms: [0, 50, 100, 200, 400, 800]
    duration_s: [0.5, 2, 10]
)");
  const DrawOutcome drawn = draw_runs(spec);
  ASSERT_EQ(drawn.runs.size(), 54u);
  std::map<std::pair<std::string, std::string>, std::set<std::uint64_t>> seeds_per_point;
  for (const auto& run : drawn.runs) {
    const YAML::Node fault = YAML::Load(run.scenario_yaml)["faults"][0];
    EXPECT_EQ(fault["kind"].as<std::string>(), "solver_overrun");
    EXPECT_EQ(fault["at_s"].as<double>(), 20.0);
    EXPECT_EQ(fault["component"].as<std::string>(), "tractor");
    ASSERT_EQ(run.grid_point.size(), 2u);
    EXPECT_EQ(fault["extra_ms"].as<std::string>(), run.grid_point[0].second);
    EXPECT_EQ(fault["duration_s"].as<std::string>(), run.grid_point[1].second);
    EXPECT_EQ(run.combination, run.index / 3);
    seeds_per_point[{run.grid_point[0].second, run.grid_point[1].second}].insert(run.seed);
  }
  EXPECT_EQ(seeds_per_point.size(), 18u);
  for (const auto& [point, seeds] : seeds_per_point) EXPECT_EQ(seeds.size(), 3u);
  // The first axis varies slowest.
  EXPECT_EQ(drawn.runs[0].grid_point[0].second, "0");
  EXPECT_EQ(drawn.runs[3].grid_point[1].second, "2");
  EXPECT_EQ(drawn.runs[9].grid_point[0].second, "50");
}

TEST_F(ScenarioDrawTest, AScenarioGridSetsScenarioKeysAndBasesWithoutAFault) {
  std::ofstream(dir_ / "other.yaml") << "name: other\nspeed_mps: 2\npath:\n  segments:\n    - line: {length_m: 30}\n";
  const CampaignSpec spec = load(R"(name: suite
grid:
  common_seeds: true
  axes:
    base: [base.yaml, other.yaml]
    scenario.plant.model: [kinematic, dynamic]
    scenario.controller: [cooperative, decentralized]
)");
  EXPECT_EQ(spec.base_file, (dir_ / "base.yaml").lexically_normal().string());  // the first of the axis
  const DrawOutcome drawn = draw_runs(spec);
  ASSERT_TRUE(drawn.error.empty()) << drawn.error;
  ASSERT_EQ(drawn.runs.size(), 8u);
  for (const auto& run : drawn.runs) {
    const YAML::Node doc = YAML::Load(run.scenario_yaml);
    EXPECT_EQ(doc["faults"].size(), 0u) << run.scenario_yaml;
    EXPECT_EQ(doc["plant"]["model"].as<std::string>(), run.grid_point[1].second);
    EXPECT_EQ(doc["controller"].as<std::string>(), run.grid_point[2].second);
    const bool other = run.grid_point[0].second.ends_with("other.yaml");
    EXPECT_EQ(doc["path"]["segments"][0]["line"]["length_m"].as<double>(), other ? 30.0 : 20.0);
    EXPECT_EQ(doc["speed_mps"].IsDefined(), other);
    // Common seeds: every combination runs the seed of its repeat, here the first.
    EXPECT_EQ(run.seed, drawn.runs[0].seed);
  }
}

TEST_F(ScenarioDrawTest, FaultAxesNeedTheGridsFault) {
  const SpecLoad loaded =
      load_campaign_text("name: x\nbase: base.yaml\ngrid:\n  axes:\n    extra_ms: [0, 50]\n", "campaign.yaml", dir_.string());
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.errors.front().to_string().rfind("campaign.yaml:4: grid.fault: fault axes need the fault they vary", 0), 0u)
      << loaded.errors.front().to_string();
}

TEST_F(ScenarioDrawTest, AMissingBaseOfTheAxisIsNamedWithItsLine) {
  const SpecLoad loaded = load_campaign_text("name: x\ngrid:\n  axes:\n    base: [base.yaml, absent.yaml]\n",
                                             "campaign.yaml", dir_.string());
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.errors.front().to_string().find("campaign.yaml:4: grid.axes.base: scenario file"), std::string::npos)
      << loaded.errors.front().to_string();
}

TEST_F(ScenarioDrawTest, BaseFaultsStayAndTheDrawnOnesFollow) {
  std::ofstream(dir_ / "base.yaml", std::ios::app) << "faults:\n  - {kind: can_bus_off, at_s: 2, duration_s: 1}\n";
  const DrawOutcome drawn = draw_runs(load(kRandom));
  const YAML::Node faults = YAML::Load(drawn.runs[0].scenario_yaml)["faults"];
  ASSERT_GE(faults.size(), 2u);
  EXPECT_EQ(faults[0]["kind"].as<std::string>(), "can_bus_off");
}

}  // namespace
}  // namespace hitch::hil::campaign
