#include "hil/campaign/campaign.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;

// A short straight drive: a few seconds of simulated time per run.
constexpr const char* kBase =
    "name: straight\nseed: 1\nduration_s: 6\nsettle_s: 1\npath:\n  segments:\n    - line: {length_m: 30}\n";

class CampaignRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hitch_campaign_run_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "straight.yaml") << kBase;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_spec(const std::string& text) {
    const fs::path spec = dir_ / "campaign.yaml";
    std::ofstream(spec) << text;
    return spec.string();
  }
  static nlohmann::json read_json(const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in, nullptr, false);
  }
  static std::string read_text(const fs::path& file) {
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  CampaignOptions options(const std::string& executable = HITCH_CLI_PATH) const {
    CampaignOptions o;
    o.out_dir = (dir_ / "out").string();
    o.executable = executable;
    o.jobs = 2;
    o.run_time_limit_s = 120.0;
    return o;
  }

  fs::path dir_;
};

TEST_F(CampaignRunTest, FourRunCampaignCompletesAndWritesItsAggregates) {
  const std::string spec = write_spec("name: four\nbase: straight.yaml\nruns: 4\nseed: 11\n");
  int progress_calls = 0;
  const CampaignOutcome outcome = run_campaign(spec, options(), [&](const Progress& p) {
    ++progress_calls;
    EXPECT_EQ(p.total, 4);
  });
  ASSERT_EQ(outcome.exit_code, 0) << (outcome.errors.empty() ? "" : outcome.errors.front());
  EXPECT_EQ(progress_calls, 4);
  const nlohmann::json campaign = read_json(dir_ / "out" / "campaign.json");
  ASSERT_FALSE(campaign.is_discarded());
  const auto& a = campaign["aggregates"];
  EXPECT_EQ(a["runs"], 4);
  EXPECT_EQ(a["completed"], 4) << read_text(dir_ / "out" / "runs" / "0000" / "hitch.log");
  EXPECT_EQ(a["incomplete"], 0);
  EXPECT_EQ(a["unsafe"], 0);
  ASSERT_EQ(campaign["runs"].size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const auto& run = campaign["runs"][static_cast<std::size_t>(k)];
    EXPECT_EQ(run["index"], k);
    EXPECT_EQ(run["scenario"]["seed"], run["seed"]);
    EXPECT_EQ(run["summary"]["seed"], run["seed"]);
    EXPECT_EQ(run["scenario"]["name"], "four-000" + std::to_string(k));
    EXPECT_TRUE(fs::exists(dir_ / "out" / run["dir"].get<std::string>() / "scenario.yaml"));
  }
  EXPECT_NE(read_text(dir_ / "out" / "campaign.md").find("| 4 | 4 | 0 | 0 |"), std::string::npos);
}

constexpr const char* kBulkyLogs[] = {"trace.csv", "can.log", "gps_tractor.nmea", "gps_trailer.nmea", "path.csv",
                                      "run.mcap"};

TEST_F(CampaignRunTest, SafeRunsKeepOnlySummaryAndEventsByDefault) {
  const std::string spec = write_spec("name: lean\nbase: straight.yaml\nruns: 2\nseed: 3\n");
  ASSERT_EQ(run_campaign(spec, options(), nullptr).exit_code, 0);
  const nlohmann::json campaign = read_json(dir_ / "out" / "campaign.json");
  ASSERT_EQ(campaign["aggregates"]["unsafe"], 0);
  for (const char* run : {"0000", "0001"}) {
    const fs::path dir = dir_ / "out" / "runs" / run;
    EXPECT_TRUE(fs::exists(dir / "summary.json")) << run;
    EXPECT_TRUE(fs::exists(dir / "events.jsonl")) << run;
    for (const char* log : kBulkyLogs) EXPECT_FALSE(fs::exists(dir / log)) << run << "/" << log;
    EXPECT_EQ(read_json(dir / "summary.json")["logs"]["keep"], "failed");
  }
}

TEST_F(CampaignRunTest, KeepLogsAllKeepsEveryRunsLogs) {
  const std::string spec = write_spec("name: full\nbase: straight.yaml\nruns: 1\nseed: 3\nkeep_logs: all\n");
  ASSERT_EQ(run_campaign(spec, options(), nullptr).exit_code, 0);
  for (const char* log : kBulkyLogs) EXPECT_TRUE(fs::exists(dir_ / "out" / "runs" / "0000" / log)) << log;
}

TEST_F(CampaignRunTest, EachRunReproducesAloneFromItsScenarioFile) {
  const std::string spec = write_spec("name: two\nbase: straight.yaml\nruns: 2\nseed: 5\n");
  ASSERT_EQ(run_campaign(spec, options(), nullptr).exit_code, 0);
  const fs::path scenario = dir_ / "out" / "runs" / "0001" / "scenario.yaml";
  const fs::path again = dir_ / "again";
  const std::string command = std::string(HITCH_CLI_PATH) + " hil run --no-plots --scenario " + scenario.string() +
                              " --out " + again.string() + " > " + (dir_ / "again.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text(dir_ / "again.log");
  const nlohmann::json original = read_json(dir_ / "out" / "runs" / "0001" / "summary.json");
  const nlohmann::json reproduced = read_json(again / "summary.json");
  EXPECT_EQ(reproduced["trace_sha256"], original["trace_sha256"]);
  EXPECT_EQ(reproduced["seed"], original["seed"]);
}

TEST_F(CampaignRunTest, CrashingRunIsRecordedAsIncompleteAndTheCampaignGoesOn) {
  // Stands in for hitch: run 0001 dies of SIGSEGV, the others run the real binary.
  const fs::path wrapper = dir_ / "crashing-hitch.sh";
  std::ofstream(wrapper) << "#!/bin/sh\ncase \"$*\" in *runs/0001*) kill -SEGV $$;; esac\nexec " << HITCH_CLI_PATH
                         << " \"$@\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const std::string spec = write_spec("name: three\nbase: straight.yaml\nruns: 3\n");
  const CampaignOutcome outcome = run_campaign(spec, options(wrapper.string()), nullptr);
  ASSERT_EQ(outcome.exit_code, 0);
  const nlohmann::json campaign = read_json(dir_ / "out" / "campaign.json");
  EXPECT_EQ(campaign["aggregates"]["runs"], 3);
  EXPECT_EQ(campaign["aggregates"]["completed"], 2);
  EXPECT_EQ(campaign["aggregates"]["incomplete"], 1);
  EXPECT_EQ(campaign["aggregates"]["unsafe"], 1);  // not completing is unsafe (spec rule 5)
  const auto& crashed = campaign["runs"][1];
  EXPECT_FALSE(crashed["completed"].get<bool>());
  EXPECT_TRUE(crashed["summary"].is_null());
  EXPECT_NE(crashed["incomplete_reason"].get<std::string>().find("killed by signal 11"), std::string::npos);
  EXPECT_NE(read_text(dir_ / "out" / "campaign.md").find("## Incomplete runs"), std::string::npos);
}

TEST_F(CampaignRunTest, InvalidSpecExitsTwoWithFileLineAndKey) {
  const std::string spec = write_spec("name: bad\nbase: straight.yaml\nruns: 0\n");
  const CampaignOutcome outcome = run_campaign(spec, options(), nullptr);
  EXPECT_EQ(outcome.exit_code, 2);
  ASSERT_FALSE(outcome.errors.empty());
  EXPECT_NE(outcome.errors.front().find("campaign.yaml:3: runs: must be >= 1"), std::string::npos) << outcome.errors.front();
  EXPECT_FALSE(fs::exists(dir_ / "out" / "campaign.json"));
}

TEST_F(CampaignRunTest, InvalidBaseScenarioExitsTwoNamingTheBase) {
  std::ofstream(dir_ / "straight.yaml", std::ios::app) << "speed_mps: fast\n";
  const std::string spec = write_spec("name: bad-base\nbase: straight.yaml\nruns: 1\n");
  const CampaignOutcome outcome = run_campaign(spec, options(), nullptr);
  EXPECT_EQ(outcome.exit_code, 2);
  ASSERT_FALSE(outcome.errors.empty());
  EXPECT_NE(outcome.errors.front().find("straight.yaml:8: speed_mps:"), std::string::npos) << outcome.errors.front();
}

}  // namespace
}  // namespace hitch::hil::campaign
