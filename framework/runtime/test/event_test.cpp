#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

TEST(EventTest, SupervisorReceivesAnOverrunInTheTickItIsRaised) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: every_tick, divisor: 1}, {name: hz10, divisor: 10}]
components:
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
  - {name: planner, type: planner, rate_group: hz10, budget_ms: 50, worker: true}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->inject_extra_execution_time(*runtime->index_of("planner"), 70'000'000, 1);
  runtime->run_lockstep(10);
  const auto& supervisor = component_as<EventSink>(*runtime, "supervisor");
  ASSERT_EQ(supervisor.received_count, 1u);
  EXPECT_EQ(supervisor.received[0].kind, EventKind::deadline_overrun);
  EXPECT_EQ(supervisor.received[0].tick, 5u);          // deadline: 50 ms after the release at 0
  EXPECT_EQ(supervisor.received_at_tick[0], 5u);       // and delivered in that tick
  EXPECT_EQ(runtime->component_names()[supervisor.received[0].component], "planner");
}

TEST(EventTest, StaleInputIsRaisedOnceAndClearedWhenFresh) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: every_tick, divisor: 1}, {name: hz2, divisor: 50}]
components:
  - {name: gps, type: tick_source, rate_group: hz2, budget_ms: 1}
  - {name: estimator, type: gain, rate_group: every_tick, budget_ms: 1}
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
connections:
  - {from: gps.out, to: estimator.in, max_age_ms: 100}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(51);
  const auto& supervisor = component_as<EventSink>(*runtime, "supervisor");
  ASSERT_EQ(supervisor.count(EventKind::stale_input), 1u);
  const Event* stale = supervisor.first(EventKind::stale_input);
  EXPECT_EQ(stale->tick, 11u);  // the first tick at which the sample of tick 0 is over 100 ms old
  EXPECT_EQ(stale->input, 0u);
  EXPECT_EQ(stale->measured_ns, 110'000'000);
  const Event* fresh = supervisor.first(EventKind::input_fresh);
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(fresh->tick, 50u);
}

TEST(EventTest, SubscriberThatFallsBehindTheRingIsToldHowManyItLost) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
event_capacity: 16
rate_groups: [{name: every_tick, divisor: 1}, {name: slow, divisor: 100}]
components:
  - {name: gps, type: tick_source, rate_group: slow, budget_ms: 1}
  - {name: a, type: gain, rate_group: every_tick, budget_ms: 1}
  - {name: supervisor, type: event_sink, rate_group: slow, budget_ms: 1, events: true}
connections:
  - {from: gps.out, to: a.in, max_age_ms: 10}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  // Each disable/enable pair of `a` raises watchdog_expired and watchdog_recovered: 40 events
  // before the supervisor's next step, in a ring of 16.
  runtime->run_lockstep(1);
  const std::size_t a = *runtime->index_of("a");
  for (int i = 0; i < 20; ++i) {
    runtime->request_deactivate(a);
    runtime->run_lockstep(1);
    runtime->request_activate(a);
    runtime->run_lockstep(1);
  }
  runtime->run_lockstep(60);  // through tick 100, the supervisor's second step
  const auto& supervisor = component_as<EventSink>(*runtime, "supervisor");
  EXPECT_GE(runtime->stats().events_raised, 40u);
  EXPECT_EQ(supervisor.received_count, 16u);
  EXPECT_EQ(supervisor.lost, runtime->stats().events_raised - 16);
}

TEST(EventTest, EventLogWritesEveryEventOnItsOwnThread) {
  std::mutex mutex;
  std::vector<std::string> lines;
  RuntimeOptions options;
  options.event_sink = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    lines.push_back(line);
  };
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: hz10, divisor: 10}]
components:
  - {name: planner, type: planner, rate_group: hz10, budget_ms: 50, worker: true}
)", options);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->inject_extra_execution_time(0, 70'000'000, 1);
  runtime->run_lockstep(10);
  runtime->flush_event_log();
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "t=0.050000 tick=5 deadline_overrun component=planner measured_ms=70.000");
  EXPECT_EQ(runtime->stats().event_log_dropped, 0u);
}

}  // namespace
}  // namespace hitch::rt::testing
