#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <thread>

#include "framework/runtime/realtime.hpp"
#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

TEST(RealtimeTest, RunsEveryRequestedTickAndMeasuresWakeUpLateness) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
clock: monotonic
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: src, type: tick_source, rate_group: all, budget_ms: 5}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  LatenessStats lateness(100);
  runtime->run_realtime(0.3, &lateness);
  EXPECT_EQ(runtime->stats().ticks, 30u);
  EXPECT_EQ(lateness.count(), 30u);
  EXPECT_GE(lateness.percentile_ns(50), 0);
  EXPECT_LE(lateness.percentile_ns(50), lateness.percentile_ns(99));
  EXPECT_LE(lateness.percentile_ns(99), lateness.max_ns());
  // Release times are the clock's: 30 ticks 10 ms apart span 290 ms.
  TickSample first;
  std::int64_t last_stamp = 0;
  component_as<TickSource>(*runtime, "src").out.read_latest(first, &last_stamp);
  EXPECT_EQ(first.tick, 29u);
}

TEST(RealtimeTest, LockstepDeploymentRefusesToRunInRealTime) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: src, type: tick_source, rate_group: all, budget_ms: 5}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  const auto warnings = runtime->run_realtime(0.1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(runtime->stats().ticks, 0u);
}

TEST(RealtimeTest, SettingsAreAppliedOrEachRefusalIsAWarning) {
  std::vector<std::string> warnings;
  int policy = -1;
  cpu_set_t cpus;
  std::thread thread([&] {
    warnings = apply_realtime_settings({10, 0, false});
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    pthread_getaffinity_np(pthread_self(), sizeof(cpus), &cpus);
  });
  thread.join();
  bool fifo_refused = false, affinity_refused = false;
  for (const auto& w : warnings) {
    fifo_refused = fifo_refused || w.find("SCHED_FIFO") != std::string::npos;
    affinity_refused = affinity_refused || w.find("affinity") != std::string::npos;
  }
  if (!fifo_refused) {
    EXPECT_EQ(policy, SCHED_FIFO);
  }
  if (!affinity_refused) {
    EXPECT_TRUE(CPU_ISSET(0, &cpus));
    EXPECT_EQ(CPU_COUNT(&cpus), 1);
  }
}

TEST(RealtimeTest, AnImpossibleCpuIsAWarningNotAFailure) {
  std::vector<std::string> warnings;
  std::thread thread([&] { warnings = apply_realtime_settings({0, 4095, false}); });
  thread.join();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("CPU affinity 4095 refused", 0), 0u);
}

}  // namespace
}  // namespace hitch::rt::testing
