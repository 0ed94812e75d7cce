#include "hil/campaign/campaign_spec.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;

class CampaignSpecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hitch_campaign_spec_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "paper-default.yaml") << "name: base\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  SpecLoad load(const std::string& text) { return load_campaign_text(text, "campaign.yaml", dir_.string()); }

  static std::string first_error(const SpecLoad& load) {
    return load.errors.empty() ? std::string("(no error)") : load.errors.front().to_string();
  }

  fs::path dir_;
};

constexpr const char* kRandomExample = R"(name: random-faults
base: paper-default.yaml
runs: 500
seed: 7
faults:
  per_run: {min: 1, max: 3}
  kinds:
    - {kind: gps_dropout, at_s: [10, 120], duration_s: [0.1, 10], antenna: [tractor, trailer, both]}
    - {kind: solver_overrun, at_s: [10, 120], duration_s: [0.2, 10], extra_ms: [50, 1000], component: [tractor, trailer]}
)";

constexpr const char* kGridExample = R"(name: overrun-sweep
base: paper-default.yaml
repeat: 3
grid:
  fault: {kind: solver_overrun, at_s: 20, component: tractor}
  axes:
    extra_ms: [0, 50, 100, 200, 400, 800]
    duration_s: [0.5, 2, 10]
)";

TEST_F(CampaignSpecTest, ReadsTheSpecsRandomExample) {
  const SpecLoad loaded = load(kRandomExample);
  ASSERT_TRUE(loaded.ok()) << first_error(loaded);
  const CampaignSpec& spec = *loaded.spec;
  EXPECT_FALSE(spec.is_grid);
  EXPECT_EQ(spec.runs, 500);
  EXPECT_EQ(spec.run_count(), 500);
  EXPECT_EQ(spec.seed, 7u);
  EXPECT_EQ(spec.faults_min, 1);
  EXPECT_EQ(spec.faults_max, 3);
  EXPECT_EQ(spec.base_file, (dir_ / "paper-default.yaml").string());
  ASSERT_EQ(spec.kinds.size(), 2u);
  EXPECT_EQ(spec.kinds[0].kind, "gps_dropout");
  ASSERT_EQ(spec.kinds[0].fields.size(), 3u);
  EXPECT_EQ(spec.kinds[0].fields[0].key, "at_s");
  EXPECT_EQ(spec.kinds[0].fields[0].kind, FieldDraw::Kind::kRange);
  EXPECT_DOUBLE_EQ(spec.kinds[0].fields[0].low, 10.0);
  EXPECT_DOUBLE_EQ(spec.kinds[0].fields[0].high, 120.0);
  EXPECT_EQ(spec.kinds[0].fields[2].kind, FieldDraw::Kind::kChoice);
  EXPECT_EQ(spec.kinds[0].fields[2].choices, (std::vector<std::string>{"tractor", "trailer", "both"}));
}

TEST_F(CampaignSpecTest, ReadsTheSpecsGridExample) {
  const SpecLoad loaded = load(kGridExample);
  ASSERT_TRUE(loaded.ok()) << first_error(loaded);
  const CampaignSpec& spec = *loaded.spec;
  EXPECT_TRUE(spec.is_grid);
  EXPECT_EQ(spec.repeat, 3);
  ASSERT_EQ(spec.axes.size(), 2u);
  EXPECT_EQ(spec.axes[0].key, "extra_ms");
  EXPECT_EQ(spec.axes[1].values, (std::vector<std::string>{"0.5", "2", "10"}));
  EXPECT_EQ(spec.grid_fixed.front(), (std::pair<std::string, std::string>{"kind", "solver_overrun"}));
  EXPECT_EQ(spec.run_count(), 6 * 3 * 3);
}

TEST_F(CampaignSpecTest, UnknownKeyNamesFileLineAndKey) {
  const SpecLoad loaded = load("name: x\nbase: paper-default.yaml\nruns: 2\nrepeats: 3\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("campaign.yaml:4: repeats:"), std::string::npos) << first_error(loaded);
}

TEST_F(CampaignSpecTest, KeepLogsDefaultsToFailedAndTakesAllOrNone) {
  const SpecLoad plain = load("name: x\nbase: paper-default.yaml\nruns: 2\n");
  ASSERT_TRUE(plain.ok()) << first_error(plain);
  EXPECT_EQ(plain.spec->keep_logs, "failed");
  for (const char* policy : {"all", "none", "failed"}) {
    const SpecLoad loaded = load(std::string("name: x\nbase: paper-default.yaml\nruns: 2\nkeep_logs: ") + policy + "\n");
    ASSERT_TRUE(loaded.ok()) << first_error(loaded);
    EXPECT_EQ(loaded.spec->keep_logs, policy);
  }
}

TEST_F(CampaignSpecTest, UnknownKeepLogsPolicyIsRefused) {
  const SpecLoad loaded = load("name: x\nbase: paper-default.yaml\nruns: 2\nkeep_logs: unsafe\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("campaign.yaml:4: keep_logs:"), std::string::npos) << first_error(loaded);
}

TEST_F(CampaignSpecTest, UnknownFaultKindIsRefused) {
  const SpecLoad loaded =
      load("name: x\nbase: paper-default.yaml\nruns: 2\nfaults:\n  kinds:\n    - {kind: meteor, at_s: 3}\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("campaign.yaml:6: faults.kinds[0].kind:"), std::string::npos)
      << first_error(loaded);
}

TEST_F(CampaignSpecTest, RangeNeedsExactlyTwoNumbers) {
  const SpecLoad loaded =
      load("name: x\nbase: paper-default.yaml\nruns: 2\nfaults:\n  kinds:\n    - {kind: nan, at_s: [1, 2, 3]}\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("faults.kinds[0].at_s: a list of numbers is a range"), std::string::npos)
      << first_error(loaded);
}

TEST_F(CampaignSpecTest, RangeLowAboveHighIsRefused) {
  const SpecLoad loaded =
      load("name: x\nbase: paper-default.yaml\nruns: 2\nfaults:\n  kinds:\n    - {kind: nan, at_s: [9, 2]}\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("range low must not exceed high"), std::string::npos) << first_error(loaded);
}

TEST_F(CampaignSpecTest, PerRunMinAboveMaxIsRefused) {
  const SpecLoad loaded = load(
      "name: x\nbase: paper-default.yaml\nruns: 2\nfaults:\n  per_run: {min: 3, max: 1}\n  kinds:\n    - {kind: nan, at_s: 1}\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("campaign.yaml:5: faults.per_run: min must not exceed max"), std::string::npos)
      << first_error(loaded);
}

TEST_F(CampaignSpecTest, RunsAndGridTogetherAreRefused) {
  const SpecLoad loaded = load(std::string(kGridExample) + "runs: 4\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("runs: a grid has one run per combination"), std::string::npos)
      << first_error(loaded);
}

TEST_F(CampaignSpecTest, GridAxisMustBeAFaultKey) {
  const SpecLoad loaded = load(
      "name: x\nbase: paper-default.yaml\ngrid:\n  fault: {kind: nan, at_s: 1}\n  axes:\n    speed_mps: [1, 2]\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("campaign.yaml:6: grid.axes.speed_mps: is not a fault key"), std::string::npos)
      << first_error(loaded);
}

TEST_F(CampaignSpecTest, MissingBaseScenarioIsNamed) {
  const SpecLoad loaded = load("name: x\nbase: absent.yaml\nruns: 1\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("campaign.yaml:2: base: scenario file"), std::string::npos) << first_error(loaded);
}

TEST_F(CampaignSpecTest, NeitherRunsNorGridIsRefused) {
  const SpecLoad loaded = load("name: x\nbase: paper-default.yaml\n");
  EXPECT_FALSE(loaded.ok());
  EXPECT_NE(first_error(loaded).find("runs: a campaign needs runs"), std::string::npos) << first_error(loaded);
}

TEST(DefaultCampaignSpecTest, DefaultSpecsLoad) {
  const char* source = std::getenv("HITCH_SOURCE_DIR");
  const fs::path root = source != nullptr ? source : ".";
  const SpecLoad random = load_campaign_file((root / "hil/campaigns/random-faults.yaml").string());
  ASSERT_TRUE(random.ok()) << (random.errors.empty() ? "" : random.errors.front().to_string());
  EXPECT_EQ(random.spec->run_count(), 500);
  EXPECT_EQ(random.spec->faults_min, 1);
  EXPECT_EQ(random.spec->faults_max, 3);
  std::set<std::string> kinds;
  for (const auto& kind : random.spec->kinds) kinds.insert(kind.kind);
  EXPECT_EQ(kinds, (std::set<std::string>{"gps_dropout", "gps_degraded", "gps_jump", "solver_overrun", "can_loss",
                                          "can_corrupt", "can_bus_off", "sensor_stuck", "sensor_noise", "nan",
                                          "actuator_stuck", "component_crash"}));
  EXPECT_TRUE(fs::is_regular_file(random.spec->base_file)) << random.spec->base_file;
  const SpecLoad sweep = load_campaign_file((root / "hil/campaigns/overrun-sweep.yaml").string());
  ASSERT_TRUE(sweep.ok()) << (sweep.errors.empty() ? "" : sweep.errors.front().to_string());
  EXPECT_TRUE(sweep.spec->is_grid);
  EXPECT_EQ(sweep.spec->run_count(), 54);
}

}  // namespace
}  // namespace hitch::hil::campaign
