#include <gtest/gtest.h>

#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

std::vector<std::string> order_names(const Runtime& runtime) {
  std::vector<std::string> names;
  for (const std::size_t i : runtime.execution_order()) names.push_back(runtime.component_names()[i]);
  return names;
}

TEST(SchedulerTest, OrderFollowsDataFlowNotDeclarationOrder) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: sink, type: event_sink, rate_group: all, budget_ms: 1, events: true}
  - {name: last, type: gain, rate_group: all, budget_ms: 1}
  - {name: middle, type: gain, rate_group: all, budget_ms: 1, parameters: {gain: 3}}
  - {name: first, type: tick_source, rate_group: all, budget_ms: 1}
connections:
  - {from: middle.out, to: last.in}
  - {from: first.out, to: middle.in}
)");
  ASSERT_TRUE(runtime);
  EXPECT_EQ(order_names(*runtime), (std::vector<std::string>{"first", "middle", "last", "sink"}));
  ASSERT_TRUE(runtime->activate());
  runtime->run_lockstep(5);
  // In data-flow order the chain's end sees the value its source wrote in the same tick.
  TickSample seen;
  component_as<Gain>(*runtime, "last").out.read_latest(seen);
  EXPECT_EQ(seen.tick, 4u);
  EXPECT_EQ(seen.value, 12.0);
}

TEST(SchedulerTest, DelayedConnectionSeesThePreviousTick) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: g, type: gain, rate_group: all, budget_ms: 1}
  - {name: src, type: tick_source, rate_group: all, budget_ms: 1}
connections:
  - {from: src.out, to: g.in, delayed: true}
)");
  ASSERT_TRUE(runtime);
  EXPECT_EQ(order_names(*runtime), (std::vector<std::string>{"g", "src"}));
  ASSERT_TRUE(runtime->activate());
  runtime->run_lockstep(5);
  TickSample seen;
  component_as<Gain>(*runtime, "g").out.read_latest(seen);
  EXPECT_EQ(seen.tick, 3u);
}

TEST(SchedulerTest, RateGroupsReleaseAtTheirDivisorsAndOffsets) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups:
  - {name: every_tick, divisor: 1}
  - {name: hz50, divisor: 2}
  - {name: hz20, divisor: 5, offset: 3}
  - {name: hz5, divisor: 20, offset: 1}
components:
  - {name: supervisor, type: tick_source, rate_group: every_tick, budget_ms: 1}
  - {name: low_level, type: tick_source, rate_group: hz50, budget_ms: 1}
  - {name: gps, type: tick_source, rate_group: hz20, budget_ms: 1}
  - {name: controller, type: tick_source, rate_group: hz5, budget_ms: 1}
)");
  ASSERT_TRUE(runtime);
  ASSERT_TRUE(runtime->activate());
  runtime->run_lockstep(100);  // one second of base ticks
  EXPECT_EQ(runtime->health(*runtime->index_of("supervisor")).steps, 100u);
  EXPECT_EQ(runtime->health(*runtime->index_of("low_level")).steps, 50u);
  EXPECT_EQ(runtime->health(*runtime->index_of("gps")).steps, 20u);
  EXPECT_EQ(runtime->health(*runtime->index_of("controller")).steps, 5u);
  TickSample last;
  std::int64_t stamp_ns = 0;
  component_as<TickSource>(*runtime, "gps").out.read_latest(last, &stamp_ns);
  EXPECT_EQ(last.tick, 98u);  // 3, 8, ..., 98
  EXPECT_EQ(stamp_ns, 980'000'000);
  component_as<TickSource>(*runtime, "controller").out.read_latest(last);
  EXPECT_EQ(last.tick, 81u);  // 1, 21, 41, 61, 81
}

TEST(SchedulerTest, HealthPortCarriesTheCountsAtEachRelease) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: hz50, divisor: 2}]
components:
  - {name: src, type: tick_source, rate_group: hz50, budget_ms: 1}
)");
  ASSERT_TRUE(runtime);
  ASSERT_TRUE(runtime->activate());
  runtime->run_lockstep(10);
  ComponentHealth health;
  ASSERT_GT(runtime->component(0).health_port().read_latest(health), 0u);
  EXPECT_EQ(health.steps, 5u);
  EXPECT_EQ(health.state, LifecycleState::active);
  EXPECT_EQ(health.overruns, 0u);
}

}  // namespace
}  // namespace hitch::rt::testing
