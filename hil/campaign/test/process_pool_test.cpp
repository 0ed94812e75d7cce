#include "hil/campaign/process_pool.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;

class ProcessPoolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hitch_process_pool_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ChildJob shell(const std::string& script, const std::string& log) {
    return {{"/bin/sh", "-c", script}, (dir_ / log).string()};
  }
  std::string read(const std::string& log) {
    std::ifstream in(dir_ / log);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  fs::path dir_;
};

TEST_F(ProcessPoolTest, CrashingChildIsRecordedAndTheOthersStillRun) {
  const std::vector<ChildJob> jobs = {shell("kill -SEGV $$", "crash.log"), shell("echo failing >&2; exit 3", "fail.log"),
                                      shell("echo fine", "fine.log")};
  std::vector<std::size_t> done_order;
  const auto results = run_children(jobs, {2, 30.0}, [&](std::size_t i, const ChildResult&) { done_order.push_back(i); });
  ASSERT_EQ(results.size(), 3u);
  EXPECT_FALSE(results[0].exited);
  EXPECT_EQ(results[0].signal, SIGSEGV);
  EXPECT_EQ(results[0].describe().rfind("killed by signal 11", 0), 0u) << results[0].describe();
  EXPECT_TRUE(results[1].exited);
  EXPECT_EQ(results[1].exit_code, 3);
  EXPECT_EQ(read("fail.log"), "failing\n");
  EXPECT_TRUE(results[2].exited);
  EXPECT_EQ(results[2].exit_code, 0);
  EXPECT_EQ(results[2].describe(), "exit 0");
  EXPECT_EQ(read("fine.log"), "fine\n");
  EXPECT_EQ(done_order.size(), 3u);
}

TEST_F(ProcessPoolTest, ChildPastItsTimeLimitIsKilled) {
  const auto results = run_children({shell("sleep 30", "sleep.log")}, {1, 0.2}, nullptr);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].timed_out);
  EXPECT_EQ(results[0].signal, SIGKILL);
  EXPECT_LT(results[0].wall_time_s, 10.0);
}

TEST_F(ProcessPoolTest, MissingExecutableIsReportedNotThrown) {
  const auto results = run_children({{{(dir_ / "absent").string()}, (dir_ / "absent.log").string()}}, {1, 5.0}, nullptr);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].started);
  EXPECT_NE(results[0].describe().find("cannot start"), std::string::npos) << results[0].describe();
}

TEST_F(ProcessPoolTest, NeverRunsMoreThanJobsAtOnce) {
  // Each child appends "+" on start and "-" on end under a lock file; the running count read
  // back from the sequence never exceeds 2.
  std::vector<ChildJob> jobs;
  const std::string log = (dir_ / "sequence").string();
  for (int i = 0; i < 6; ++i) {
    jobs.push_back(shell("flock " + log + ".lock sh -c 'printf + >> " + log + "'; sleep 0.5; flock " + log +
                             ".lock sh -c 'printf - >> " + log + "'",
                         "job" + std::to_string(i) + ".log"));
  }
  run_children(jobs, {2, 30.0}, nullptr);
  const std::string sequence = read("sequence");
  ASSERT_EQ(sequence.size(), 12u);
  int running = 0, most = 0;
  for (char c : sequence) {
    running += c == '+' ? 1 : -1;
    most = std::max(most, running);
  }
  EXPECT_EQ(most, 2);
}

}  // namespace
}  // namespace hitch::hil::campaign
