// `hitch campaign run` as a real process: stopped by SIGINT or SIGTERM it keeps its finished runs,
// writes a partial campaign.json/campaign.md (or shard.json) and exits 130/143, and --resume
// finishes it into what an uninterrupted run writes. Bad --shard values exit 2.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "hil/campaign/campaign.hpp"
#include "hil/campaign/campaign_merge.hpp"
#include "hil/campaign/campaign_report.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kBase =
    "name: straight\nseed: 1\nduration_s: 12\nsettle_s: 1\npath:\n  segments:\n    - line: {length_m: 60}\n";
constexpr const char* kSpec = "name: stop\nbase: straight.yaml\nruns: 8\nseed: 4\n";

// The first differences as a JSON patch, short enough to read in a failure message.
std::string differences(const json& from, const json& to) {
  const std::string patch = json::diff(from, to).dump();
  return patch.size() > 1500 ? patch.substr(0, 1500) + "..." : patch;
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in, nullptr, false);
}

pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string hitch = HITCH_CLI_PATH;
    argv.push_back(hitch.data());
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run_to_end(const std::vector<std::string>& args, const fs::path& log) { return wait_exit(start(args, log)); }

std::string log_text(const fs::path& log);

// Runs the campaign has recorded: it prints "run NNNN safe (k/n done, ...)" for each, after
// reaping it. (A run's summary.json alone is not enough: its process may still be exiting,
// and a run stopped then is not kept.)
int recorded_runs(const fs::path& log) {
  const std::string text = log_text(log);
  int n = 0;
  for (auto at = text.find(" done, "); at != std::string::npos; at = text.find(" done, ", at + 1)) ++n;
  return n;
}

// Waits until the campaign logging to `log` has recorded `runs` runs (at most 120 s).
bool wait_for_runs(const fs::path& log, int runs) {
  for (int i = 0; i < 12000; ++i) {
    if (recorded_runs(log) >= runs) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string log_text(const fs::path& log) {
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class CampaignSignalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hitch_campaign_signal_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "straight.yaml") << kBase;
    std::ofstream(dir_ / "campaign.yaml") << kSpec;
    spec_ = (dir_ / "campaign.yaml").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  json local_run(const std::optional<Shard>& shard, const fs::path& out) const {
    CampaignOptions o;
    o.out_dir = out.string();
    o.executable = HITCH_CLI_PATH;
    o.jobs = 2;
    o.shard = shard;
    const auto outcome = run_campaign(spec_, o, nullptr);
    EXPECT_EQ(outcome.exit_code, 0);
    return read_json(outcome.json_path);
  }

  fs::path dir_;
  std::string spec_;
};

TEST_F(CampaignSignalTest, SigintKeepsFinishedRunsAndResumeFinishesIt) {
  const fs::path out = dir_ / "out";
  const pid_t pid = start({"campaign", "run", "--spec", spec_, "--out", out.string(), "--jobs", "1"}, dir_ / "run.log");
  ASSERT_TRUE(wait_for_runs(dir_ / "run.log", 2));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << log_text(dir_ / "run.log");
  EXPECT_NE(log_text(dir_ / "run.log").find("hitch campaign run --resume " + out.string()), std::string::npos);
  const json partial = read_json(out / "campaign.json");
  ASSERT_FALSE(partial.is_discarded());
  EXPECT_EQ(partial["state"], "interrupted");
  const int kept = partial["aggregates"]["runs"].get<int>();
  EXPECT_GE(kept, 2);
  EXPECT_LT(kept, 8);
  for (const auto& run : partial["runs"]) EXPECT_TRUE(run["completed"].get<bool>()) << run["index"];
  std::ifstream md(out / "campaign.md");
  std::ostringstream md_text;
  md_text << md.rdbuf();
  EXPECT_NE(md_text.str().find(fmt::format("**interrupted: {} of 8 runs finished.**", kept)), std::string::npos)
      << md_text.str();

  ASSERT_EQ(run_to_end({"campaign", "run", "--resume", out.string(), "--jobs", "2"}, dir_ / "resume.log"), 0)
      << log_text(dir_ / "resume.log");
  const json resumed = read_json(out / "campaign.json");
  EXPECT_EQ(resumed["state"], "complete");
  EXPECT_EQ(resumed["aggregates"]["runs"], 8);
  const json fresh = without_execution(local_run(std::nullopt, dir_ / "fresh"));
  EXPECT_TRUE(without_execution(resumed).dump(1) == fresh.dump(1)) << differences(fresh, without_execution(resumed));
}

TEST_F(CampaignSignalTest, SigtermTwiceStopsAShardWhichResumesAndMerges) {
  const fs::path shard0 = dir_ / "shard0";
  const pid_t pid = start({"campaign", "run", "--spec", spec_, "--out", shard0.string(), "--shard", "0/2", "--jobs", "1"},
                          dir_ / "shard0.log");
  ASSERT_TRUE(wait_for_runs(dir_ / "shard0.log", 1));
  ::kill(pid, SIGTERM);
  ::kill(pid, SIGTERM);  // a second signal while it is already stopping changes nothing
  EXPECT_EQ(wait_exit(pid), 143) << log_text(dir_ / "shard0.log");
  const json partial = read_json(shard0 / "shard.json");
  ASSERT_FALSE(partial.is_discarded());
  EXPECT_EQ(partial["state"], "interrupted");
  EXPECT_LT(partial["runs"].size(), 4u);
  EXPECT_FALSE(fs::exists(shard0 / "campaign.json"));
  // Not mergeable until it is finished.
  local_run(Shard{1, 2}, dir_ / "shard1");
  EXPECT_EQ(merge_shards((dir_ / "early").string(), {shard0.string(), (dir_ / "shard1").string()}).exit_code, 2);

  ASSERT_EQ(run_to_end({"campaign", "run", "--resume", shard0.string()}, dir_ / "resume.log"), 0)
      << log_text(dir_ / "resume.log");
  EXPECT_EQ(read_json(shard0 / "shard.json")["state"], "complete");
  const auto merged = merge_shards((dir_ / "merged").string(), {shard0.string(), (dir_ / "shard1").string()});
  ASSERT_EQ(merged.exit_code, 0) << (merged.errors.empty() ? "" : merged.errors.front());
  EXPECT_EQ(merged.runs, 8);
}

TEST_F(CampaignSignalTest, ShardOutsideItsCountExitsTwoAndRunsNothing) {
  for (const char* shard : {"5/4", "0/0", "4/4", "one/two"}) {
    const fs::path out = dir_ / "bad";
    EXPECT_EQ(run_to_end({"campaign", "run", "--spec", spec_, "--out", out.string(), "--shard", shard}, dir_ / "bad.log"), 2)
        << shard;
    EXPECT_NE(log_text(dir_ / "bad.log").find(std::string("--shard ") + shard + ":"), std::string::npos)
        << log_text(dir_ / "bad.log");
    EXPECT_FALSE(fs::exists(out)) << shard;
  }
}

TEST_F(CampaignSignalTest, ResumeRefusesACampaignWhoseSpecChanged) {
  const fs::path out = dir_ / "out";
  const pid_t pid = start({"campaign", "run", "--spec", spec_, "--out", out.string(), "--jobs", "1"}, dir_ / "run.log");
  ASSERT_TRUE(wait_for_runs(dir_ / "run.log", 1));
  ::kill(pid, SIGINT);
  ASSERT_EQ(wait_exit(pid), 130);
  std::ofstream(spec_, std::ios::trunc) << "name: stop\nbase: straight.yaml\nruns: 8\nseed: 5\n";
  EXPECT_EQ(run_to_end({"campaign", "run", "--resume", out.string()}, dir_ / "resume.log"), 2);
  EXPECT_NE(log_text(dir_ / "resume.log").find((out / "campaign.json").string() + ": identity: the spec"),
            std::string::npos)
      << log_text(dir_ / "resume.log");
  EXPECT_EQ(read_json(out / "campaign.json")["state"], "interrupted");
}

}  // namespace
}  // namespace hitch::hil::campaign
