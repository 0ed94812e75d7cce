// The distributed cooperative set as two processes over real Cyclone DDS on loopback: this
// process runs the tractor side and the paper-path loop, hitch_distributed_trailer_node the
// trailer side.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "app/distributed/child_process.hpp"
#include "app/distributed/distributed_tractor.hpp"
#include "app/distributed/test/test_system.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::distributed {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kGenerousDeadlineNs = 10'000'000'000;  // a loaded 2-core machine under ASan

struct TwoProcesses {
  test::Deployment deployment;
  std::unique_ptr<ChildProcess> trailer;
  std::unique_ptr<TractorSide> side;
  std::unique_ptr<TractorLink> link;
};

// Starts the trailer process and waits (up to 20 s) until both endpoints are matched.
void start(TwoProcesses& p, const std::string& name, const LoopOptions& options) {
  p.deployment = test::make_deployment(name);
  p.trailer = std::make_unique<ChildProcess>(HITCH_DISTRIBUTED_TRAILER_NODE, std::vector<std::string>{p.deployment.path, "60"});
  ASSERT_TRUE(p.trailer->started());
  std::string error;
  const auto settings = load_link_settings(p.deployment.path, error);
  ASSERT_TRUE(settings) << error;
  EXPECT_EQ(settings->request_topic, test::security_on() ? "hitch_distributed_request" : "test_distributed_request");
  p.side = TractorSide::create(options.nmpc, error);
  ASSERT_TRUE(p.side) << error;
  p.link = open_tractor_link(*settings, error);
  ASSERT_TRUE(p.link) << error;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (!p.link->peer_matched() && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(p.link->peer_matched());
}

TEST(DistributedTwoProcessTest, TwoHundredSamplesSteerBitForBitLikeTheSingleProcessSetWithoutAllocating) {
  const reference::Path path = reference::paper_path();
  const LoopOptions options;
  constexpr std::uint32_t kSamples = test::kComparedSamples;
  const auto expected = test::single_process_run(path, options, kSamples);
  ASSERT_EQ(expected.size(), kSamples);
  ASSERT_TRUE(test::steers_into_the_first_arc(expected));

  TwoProcesses p;
  ASSERT_NO_FATAL_FAILURE(start(p, "identical", options));
  DistributedTractor tractor(*p.side, *p.link, {kGenerousDeadlineNs, 20'000});
  std::string loop_error;
  const auto loop = PaperLoop::create(path, options, loop_error);
  ASSERT_TRUE(loop) << loop_error;
  std::vector<LoopSample> got(kSamples);
  ASSERT_TRUE(loop->step(tractor, got[0]));
  std::size_t allocations = 0;
  {
    testing::AllocationCounter counter;  // this thread only: the bridge's threads do the DDS calls
    for (std::uint32_t j = 1; j < kSamples; ++j) ASSERT_TRUE(loop->step(tractor, got[j]));
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(tractor.counts().on_time, kSamples);
  EXPECT_EQ(tractor.counts().missed, 0u);
  EXPECT_EQ(tractor.counts().rejected, 0u);
  for (std::uint32_t j = 0; j < kSamples; ++j) {
    EXPECT_EQ(got[j].tractor_rad, expected[j].tractor_rad) << "sample " << j;
    EXPECT_EQ(got[j].trailer_rad, expected[j].trailer_rad) << "sample " << j;
    EXPECT_TRUE(got[j].partner_on_time);
    EXPECT_GT(got[j].trailer_solve_ns, 0);               // measured in the trailer process
    EXPECT_GE(got[j].exchange_ns, got[j].trailer_solve_ns);
  }
  // SIGTERM ends the trailer's loop and it exits by itself, not by the signal. (Its exit code is
  // not asserted: under LeakSanitizer a leak inside a library would change it.)
  const int status = p.trailer->signal_and_wait(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status)) << "wait status " << status;
  test::remove_deployment(p.deployment);
}

TEST(DistributedTwoProcessTest, KilledTrailerIsCountedAsMissedAndTheShiftedPlanKeepsSteering) {
  const reference::Path path = reference::paper_path();
  const LoopOptions options;
  TwoProcesses p;
  ASSERT_NO_FATAL_FAILURE(start(p, "kill", options));
  DistributedTractor before(*p.side, *p.link, {kGenerousDeadlineNs, 20'000});
  std::string loop_error;
  const auto loop = PaperLoop::create(path, options, loop_error);
  ASSERT_TRUE(loop) << loop_error;
  LoopSample sample;
  constexpr std::uint32_t kBefore = 10;
  for (std::uint32_t j = 0; j < kBefore; ++j) ASSERT_TRUE(loop->step(before, sample));
  ASSERT_EQ(before.counts().on_time, kBefore);
  ASSERT_EQ(p.side->trailer_plan_sample(), kBefore - 1);

  // What the newest plan (of sample 9) gives each later sample, shifted.
  constexpr std::uint32_t kAfter = 10;
  std::vector<double> shifted;
  for (std::uint32_t i = 0; i < kAfter; ++i) shifted.push_back(p.side->trailer_steering(kBefore + i));
  p.trailer->signal_and_wait(SIGKILL);

  constexpr std::int64_t kShortDeadlineNs = 30'000'000;
  DistributedTractor after(*p.side, *p.link, {kShortDeadlineNs, 20'000});
  const auto started = std::chrono::steady_clock::now();
  for (std::uint32_t i = 0; i < kAfter; ++i) {
    ASSERT_TRUE(loop->step(after, sample));
    EXPECT_FALSE(sample.partner_on_time);
    EXPECT_EQ(sample.trailer_rad, shifted[i]) << "sample " << kBefore + i;
    EXPECT_TRUE(std::isfinite(sample.tractor_rad));
    EXPECT_LT(std::abs(sample.tractor_rad), options.nmpc.tractor_steer_limit_rad + 1e-9);
  }
  const auto elapsed = std::chrono::steady_clock::now() - started;
  EXPECT_EQ(after.counts().missed, kAfter);
  EXPECT_EQ(after.counts().on_time, 0u);
  // Each miss waits for its deadline and no longer: 10 x 30 ms, far from hanging.
  EXPECT_GE(elapsed, std::chrono::nanoseconds(kAfter * kShortDeadlineNs));
  EXPECT_LT(elapsed, 5s);
  test::remove_deployment(p.deployment);
}

}  // namespace
}  // namespace hitch::distributed
