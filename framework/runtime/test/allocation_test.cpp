#include <gtest/gtest.h>

#include "framework/runtime/test/test_components.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::rt::testing {
namespace {

// Every path of a tick: inline and worker steps, fallback and cycle slips, events to a
// subscriber and to the event log, stale inputs, watchdog expiry, recording.
std::string graph(const char* clock) {
  return std::string("base_rate_hz: 100\nclock: ") + clock + R"(
rate_groups: [{name: every_tick, divisor: 1}, {name: hz20, divisor: 5}, {name: hz5, divisor: 20}]
components:
  - {name: gps, type: tick_source, rate_group: hz5, budget_ms: 1}
  - {name: filter, type: noisy_filter, rate_group: hz20, budget_ms: 2}
  - {name: planner, type: planner, rate_group: hz20, budget_ms: 50, worker: true}
  - {name: monitor, type: plan_monitor, rate_group: every_tick, budget_ms: 1}
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
connections:
  - {from: gps.out, to: filter.in, max_age_ms: 60}
  - {from: filter.out, to: planner.in}
  - {from: planner.plan, to: monitor.plan}
)";
}

TEST(AllocationTest, LockstepTicksAllocateNothingAfterActivation) {
  RuntimeOptions options;
  options.event_sink = [](const std::string&) {};
  options.record_path = ::testing::TempDir() + "allocation_test.hlog";
  auto runtime = make_runtime(graph("simulated"), options);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(10);
  const std::size_t planner = *runtime->index_of("planner");
  std::size_t allocations = 0;
  {
    hitch::testing::AllocationCounter counter;
    runtime->inject_extra_execution_time(planner, 120'000'000, 2);
    runtime->run_lockstep(300);
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(runtime->health(planner).overruns, 2u);      // the fallback path ran
  EXPECT_GE(runtime->health(planner).cycle_slips, 1u);
  EXPECT_GT(runtime->stats().events_raised, 0u);
}

TEST(AllocationTest, RealTimeTicksAllocateNothingAfterActivation) {
  RuntimeOptions options;
  options.event_sink = [](const std::string&) {};
  auto runtime = make_runtime(graph("monotonic"), options);
  ASSERT_TRUE(runtime && runtime->activate());
  for (int i = 0; i < 10; ++i) runtime->tick();
  std::size_t allocations = 0;
  {
    hitch::testing::AllocationCounter counter;
    for (int i = 0; i < 300; ++i) runtime->tick();
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(runtime->stats().ticks, 310u);
}

}  // namespace
}  // namespace hitch::rt::testing
