// Shards, their merge and hitch campaign status against real runs of the hitch binary: the
// merge of N shards is the local run's campaign.json byte for byte once where and when each ran
// is left out, and every kind of bad shard is refused, naming its file, with nothing merged.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/campaign/campaign.hpp"
#include "hil/campaign/campaign_merge.hpp"
#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/campaign_status.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kBase =
    "name: straight\nseed: 1\nduration_s: 6\nsettle_s: 1\npath:\n  segments:\n    - line: {length_m: 30}\n";
constexpr const char* kSpec =
    "name: shards\nbase: straight.yaml\nruns: 5\nseed: 21\nfaults:\n  per_run: {min: 1, max: 1}\n  kinds:\n"
    "    - {kind: gps_dropout, at_s: [2, 4], duration_s: [0.5, 1.5], antenna: [tractor, trailer]}\n";

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first differences as a JSON patch, short enough to read in a failure message.
std::string differences(const json& from, const json& to) {
  const std::string patch = json::diff(from, to).dump();
  return patch.size() > 1500 ? patch.substr(0, 1500) + "..." : patch;
}

json read_json(const fs::path& file) { return json::parse(read_text(file), nullptr, false); }

// campaign.md without its "Ran ..." line, the one that says where and when.
std::string markdown_without_execution(const fs::path& file) {
  std::istringstream in(read_text(file));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("Ran ", 0) != 0) out += line + "\n";
  }
  return out;
}

// One local run and its three shards, made once for every test here.
class CampaignShardTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hitch_campaign_shard_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "straight.yaml") << kBase;
    std::ofstream(dir_ / "campaign.yaml") << kSpec;
    CampaignOptions local = options(dir_ / "local", 2);
    local_ok_ = run_campaign((dir_ / "campaign.yaml").string(), local, nullptr).exit_code == 0;
    for (int k = 0; k < 3; ++k) {
      CampaignOptions shard = options(shard_dir(k), 1);
      shard.shard = Shard{k, 3};
      shards_ok_ = run_campaign((dir_ / "campaign.yaml").string(), shard, nullptr).exit_code == 0 && shards_ok_;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static CampaignOptions options(const fs::path& out, int jobs) {
    CampaignOptions o;
    o.out_dir = out.string();
    o.executable = HITCH_CLI_PATH;
    o.jobs = jobs;
    o.run_time_limit_s = 120.0;
    return o;
  }
  static fs::path shard_dir(int k) { return dir_ / "shards" / std::to_string(k); }
  static std::vector<std::string> all_shards() {
    return {shard_dir(0).string(), shard_dir(1).string(), shard_dir(2).string()};
  }
  // A copy of shard k to spoil.
  static fs::path copy_of_shard(int k, const std::string& name) {
    const fs::path copy = dir_ / name;
    fs::remove_all(copy);
    fs::copy(shard_dir(k), copy, fs::copy_options::recursive);
    return copy;
  }
  static void expect_refused(const MergeOutcome& outcome, const fs::path& out, const std::string& file,
                             const std::string& says) {
    EXPECT_EQ(outcome.exit_code, 2);
    bool named = false;
    for (const auto& e : outcome.errors) named = named || (e.find(file) != std::string::npos && e.find(says) != std::string::npos);
    EXPECT_TRUE(named) << "no error names " << file << " with '" << says << "'; first: "
                       << (outcome.errors.empty() ? "(none)" : outcome.errors.front());
    EXPECT_FALSE(fs::exists(out / "campaign.json"));
    EXPECT_FALSE(fs::exists(out / "campaign.md"));
  }

  static inline fs::path dir_;
  static inline bool local_ok_ = false;
  static inline bool shards_ok_ = true;
};

TEST_F(CampaignShardTest, ShardHoldsExactlyTheRunsKModNAndWritesShardJson) {
  ASSERT_TRUE(shards_ok_);
  const json shard = read_json(shard_dir(1) / "shard.json");
  ASSERT_FALSE(shard.is_discarded());
  EXPECT_EQ(shard["schema"], "hitch.hil.campaign-shard/1");
  EXPECT_EQ(shard["shard"], (json{{"index", 1}, {"count", 3}}));
  EXPECT_EQ(shard["state"], "complete");
  EXPECT_EQ(shard["runs_planned"], 5);
  ASSERT_EQ(shard["runs"].size(), 2u);
  EXPECT_EQ(shard["runs"][0]["index"], 1);
  EXPECT_EQ(shard["runs"][1]["index"], 4);
  EXPECT_TRUE(fs::exists(shard_dir(1) / "runs" / "0004" / "summary.json"));
  EXPECT_FALSE(fs::exists(shard_dir(1) / "runs" / "0000"));
  EXPECT_FALSE(fs::exists(shard_dir(1) / "campaign.json"));
}

TEST_F(CampaignShardTest, MergedShardsAreTheLocalRunApartFromWhereAndWhenTheyRan) {
  ASSERT_TRUE(local_ok_ && shards_ok_);
  const fs::path merged = dir_ / "merged";
  const MergeOutcome outcome = merge_shards(merged.string(), {shard_dir(2).string(), shard_dir(0).string(), shard_dir(1).string()});
  ASSERT_EQ(outcome.exit_code, 0) << (outcome.errors.empty() ? "" : outcome.errors.front());
  const json local = read_json(dir_ / "local" / "campaign.json");
  const json joined = read_json(merged / "campaign.json");
  ASSERT_EQ(local["aggregates"]["runs"], 5);
  EXPECT_GT(local["aggregates"]["fault_kinds"]["gps_dropout"]["injected"].get<int>(), 0);
  EXPECT_TRUE(without_execution(joined).dump(1) == without_execution(local).dump(1))
      << differences(without_execution(local), without_execution(joined));
  EXPECT_TRUE(markdown_without_execution(merged / "campaign.md") == markdown_without_execution(dir_ / "local" / "campaign.md"));
  EXPECT_EQ(joined["execution"]["shards"].size(), 3u);
  EXPECT_EQ(joined["jobs"], 3);
  // The run folders are there as in a local campaign, so its reproduce lines work from DIR.
  for (int k = 0; k < 5; ++k) {
    const fs::path summary = merged / "runs" / fmt::format("{:04d}", k) / "summary.json";
    ASSERT_TRUE(fs::exists(summary)) << summary;
    EXPECT_EQ(read_json(summary)["trace_sha256"], local["runs"][static_cast<std::size_t>(k)]["summary"]["trace_sha256"]);
  }
}

TEST_F(CampaignShardTest, MissingShardIsNamedAndNothingIsMerged) {
  ASSERT_TRUE(shards_ok_);
  const fs::path out = dir_ / "out-missing";
  const MergeOutcome outcome = merge_shards(out.string(), {shard_dir(0).string(), shard_dir(2).string()});
  expect_refused(outcome, out, "missing shard 1/3", "");
  EXPECT_EQ(outcome.failed_shards, std::vector<int>{1});
}

TEST_F(CampaignShardTest, ShardListedTwiceIsRefused) {
  ASSERT_TRUE(shards_ok_);
  const fs::path out = dir_ / "out-twice";
  const fs::path again = copy_of_shard(1, "shard1-again");
  const MergeOutcome outcome = merge_shards(out.string(), {shard_dir(0).string(), shard_dir(1).string(), again.string(),
                                                           shard_dir(2).string()});
  expect_refused(outcome, out, (again / "shard.json").string(), "listed twice");
}

TEST_F(CampaignShardTest, ShardOfAnotherSeedIsRefused) {
  ASSERT_TRUE(shards_ok_);
  const fs::path other = dir_ / "other-seed";
  fs::create_directories(other);
  std::ofstream(other / "straight.yaml") << kBase;
  std::string spec = kSpec;
  spec.replace(spec.find("seed: 21"), 8, "seed: 22");
  std::ofstream(other / "campaign.yaml") << spec;
  CampaignOptions o = options(other / "shard1", 1);
  o.shard = Shard{1, 3};
  ASSERT_EQ(run_campaign((other / "campaign.yaml").string(), o, nullptr).exit_code, 0);
  const fs::path out = dir_ / "out-seed";
  const MergeOutcome outcome =
      merge_shards(out.string(), {shard_dir(0).string(), (other / "shard1").string(), shard_dir(2).string()});
  expect_refused(outcome, out, (other / "shard1" / "shard.json").string(), "seed: differs");
}

TEST_F(CampaignShardTest, SpecChangedBetweenShardsIsRefused) {
  ASSERT_TRUE(shards_ok_);
  // The same runs, but the spec file is not the one the other shards ran.
  const fs::path changed = copy_of_shard(2, "shard2-changed-spec");
  json shard = read_json(changed / "shard.json");
  shard["identity"]["spec_sha256"] = std::string(64, '0');
  std::ofstream(changed / "shard.json") << shard.dump(1);
  const fs::path out = dir_ / "out-changed";
  const MergeOutcome outcome = merge_shards(out.string(), {shard_dir(0).string(), shard_dir(1).string(), changed.string()});
  expect_refused(outcome, out, (changed / "shard.json").string(), "identity: differs");
}

TEST_F(CampaignShardTest, NewerSchemaIsRefusedNamingTheFile) {
  ASSERT_TRUE(shards_ok_);
  const fs::path newer = copy_of_shard(0, "shard0-newer");
  json shard = read_json(newer / "shard.json");
  shard["schema"] = "hitch.hil.campaign-shard/2";
  std::ofstream(newer / "shard.json") << shard.dump(1);
  const fs::path out = dir_ / "out-newer";
  const MergeOutcome outcome = merge_shards(out.string(), {newer.string(), shard_dir(1).string(), shard_dir(2).string()});
  expect_refused(outcome, out, (newer / "shard.json").string(), "is newer than this hitch reads");
}

TEST_F(CampaignShardTest, TruncatedShardFileIsRefusedNamingTheFile) {
  ASSERT_TRUE(shards_ok_);
  const fs::path cut = copy_of_shard(1, "shard1-truncated");
  const std::string text = read_text(cut / "shard.json");
  std::ofstream(cut / "shard.json", std::ios::trunc) << text.substr(0, text.size() / 2);
  const fs::path out = dir_ / "out-truncated";
  const MergeOutcome outcome = merge_shards(out.string(), {shard_dir(0).string(), cut.string(), shard_dir(2).string()});
  expect_refused(outcome, out, (cut / "shard.json").string(), "not complete JSON");
}

TEST_F(CampaignShardTest, UnfinishedShardIsRefusedWithTheResumeCommand) {
  ASSERT_TRUE(shards_ok_);
  const fs::path part = copy_of_shard(0, "shard0-interrupted");
  json shard = read_json(part / "shard.json");
  shard["state"] = "interrupted";
  shard["runs"].erase(1);
  std::ofstream(part / "shard.json") << shard.dump(1);
  const fs::path out = dir_ / "out-interrupted";
  const MergeOutcome outcome = merge_shards(out.string(), {part.string(), shard_dir(1).string(), shard_dir(2).string()});
  expect_refused(outcome, out, (part / "shard.json").string(), "hitch campaign run --resume " + part.string());
}

TEST_F(CampaignShardTest, ShardHoldingAnotherShardsRunIsRefused) {
  ASSERT_TRUE(shards_ok_);
  const fs::path wrong = copy_of_shard(0, "shard0-wrong-runs");
  json shard = read_json(wrong / "shard.json");
  shard["runs"][1]["index"] = 4;  // run 4 is shard 1's
  std::ofstream(wrong / "shard.json") << shard.dump(1);
  const fs::path out = dir_ / "out-wrong-runs";
  const MergeOutcome outcome = merge_shards(out.string(), {wrong.string(), shard_dir(1).string(), shard_dir(2).string()});
  expect_refused(outcome, out, (wrong / "shard.json").string(), "runs:");
}

TEST_F(CampaignShardTest, StatusCountsShardsAndRunsSoFar) {
  ASSERT_TRUE(shards_ok_);
  const fs::path dir = dir_ / "status";
  fs::create_directories(dir / "shards");
  fs::copy(shard_dir(0), dir / "shards" / "0", fs::copy_options::recursive);
  fs::copy(shard_dir(2), dir / "shards" / "2", fs::copy_options::recursive);
  const StatusReport report = campaign_status(dir.string());
  ASSERT_EQ(report.exit_code, 0) << report.error;
  EXPECT_NE(report.text.find("campaign shards: 2 of 3 shards complete"), std::string::npos) << report.text;
  EXPECT_NE(report.text.find("runs: 3 of 5 done, 3 completed, 0 incomplete, 0 unsafe"), std::string::npos) << report.text;
  EXPECT_NE(report.text.find("shard 2/3: complete, 1 of 1 runs"), std::string::npos) << report.text;
  EXPECT_EQ(campaign_status((dir_ / "nothing-here").string()).exit_code, 2);
}

TEST_F(CampaignShardTest, StatusShowsTheOtherCountsOfTheAggregates) {
  const fs::path dir = dir_ / "status-counts";
  fs::create_directories(dir);
  const json campaign = {{"name", "counted"},
                         {"state", "running"},
                         {"runs_planned", 10},
                         {"wall_time_s", 4.0},
                         {"aggregates",
                          {{"runs", 3},
                           {"completed", 3},
                           {"incomplete", 0},
                           {"unsafe", 1},
                           {"unsafe_reasons", {{"corridor", 1}}},
                           {"fault_kinds", json::object()},
                           {"availability",
                            {{"runs", 3}, {"finished", 2}, {"ride_through_defects", json::array({1})},
                             {"fault_kinds", {{"nan", {{"runs", 1}}}}}}}}}};
  std::ofstream(dir / "campaign.json") << campaign.dump();
  const StatusReport report = campaign_status(dir.string());
  ASSERT_EQ(report.exit_code, 0) << report.error;
  EXPECT_NE(report.text.find("campaign counted: running, 4.0 s\nruns: 3 of 10 done, 3 completed, 0 incomplete, 1 unsafe\n"),
            std::string::npos)
      << report.text;
  EXPECT_NE(report.text.find("availability: finished 2, ride_through_defects 1, runs 3\n"), std::string::npos) << report.text;
  EXPECT_NE(report.text.find("unsafe_reasons: corridor 1\n"), std::string::npos) << report.text;
}

}  // namespace
}  // namespace hitch::hil::campaign
