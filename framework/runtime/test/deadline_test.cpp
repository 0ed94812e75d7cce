#include <gtest/gtest.h>

#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

// 100 Hz base; a 5 Hz planner on a worker whose budget is its whole period (200 ms).
constexpr const char* kLockstepGraph = R"(
base_rate_hz: 100
rate_groups: [{name: every_tick, divisor: 1}, {name: hz5, divisor: 20}]
components:
  - {name: src, type: tick_source, rate_group: every_tick, budget_ms: 1}
  - {name: planner, type: planner, rate_group: hz5, budget_ms: 200, worker: true}
  - {name: monitor, type: plan_monitor, rate_group: every_tick, budget_ms: 1}
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
connections:
  - {from: src.out, to: planner.in}
  - {from: planner.plan, to: monitor.plan}
)";

Plan latest_plan(Runtime& runtime) {
  Plan plan;
  component_as<Planner>(runtime, "planner").plan.read_latest(plan);
  return plan;
}

TEST(DeadlineTest, WorkerResultIsPublishedAtItsDeadline) {
  auto runtime = make_runtime(kLockstepGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(20);  // ticks 0..19: released at 0, deadline at 20
  EXPECT_EQ(component_as<PlanMonitor>(*runtime, "monitor").plans_seen, 0u);
  runtime->run_lockstep(1);
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 0u);
  EXPECT_EQ(latest_plan(*runtime).steering_rad[1], 1.0);  // input tick 0, + index 1
}

// The same graph with the planner publishing on completion (budget 100 ms).
std::string on_completion_graph() {
  std::string g = kLockstepGraph;
  const std::string worker = "budget_ms: 200, worker: true}";
  g.replace(g.find(worker), worker.size(), "budget_ms: 100, worker: true, publish: on_completion}");
  return g;
}

TEST(DeadlineTest, LockstepOnCompletionPublishesInTheReleaseTickOrAtItsSimulatedCompletion) {
  auto runtime = make_runtime(on_completion_graph());
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(1);  // released at tick 0, no extra time: published in tick 0
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 0u);
  const std::size_t planner = *runtime->index_of("planner");
  runtime->run_lockstep(19);
  runtime->inject_extra_execution_time(planner, 45'000'000, 1);  // the release at tick 20: done at 25
  runtime->run_lockstep(5);                                      // ticks 20..24
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 0u);
  runtime->run_lockstep(1);  // tick 25
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 20u);
  EXPECT_EQ(runtime->health(planner).overruns, 0u);
  runtime->run_lockstep(14);
  runtime->inject_extra_execution_time(planner, 150'000'000, 1);  // the release at tick 40: past its budget
  runtime->run_lockstep(11);                                      // through tick 50, its deadline
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 20u);          // shifted, never the late result
  EXPECT_EQ(latest_plan(*runtime).shifts, 1u);
  EXPECT_EQ(runtime->health(planner).overruns, 1u);
}

TEST(DeadlineTest, LockstepInjectedExtraTimePastBudgetTakesTheShiftedPlan) {
  auto runtime = make_runtime(kLockstepGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  const std::size_t planner = *runtime->index_of("planner");
  runtime->run_lockstep(40);                                              // plan of tick 0 is out
  runtime->inject_extra_execution_time(planner, 250'000'000, 1);          // the release at tick 40
  runtime->run_lockstep(21);                                              // through tick 60
  const Plan plan = latest_plan(*runtime);
  EXPECT_EQ(plan.computed_at_tick, 20u);  // the plan released at 20, shifted once
  EXPECT_EQ(plan.shifts, 1u);
  EXPECT_EQ(plan.steering_rad[0], 20.0 + 1.0);
  const ComponentHealth& health = runtime->health(planner);
  EXPECT_EQ(health.overruns, 1u);
  EXPECT_EQ(health.cycle_slips, 1u);  // 250 ms of work still runs at the release at tick 60
  EXPECT_EQ(health.max_exec_ns, 250'000'000);
  const auto& supervisor = component_as<EventSink>(*runtime, "supervisor");
  const Event* overrun = supervisor.first(EventKind::deadline_overrun);
  ASSERT_NE(overrun, nullptr);
  EXPECT_EQ(overrun->tick, 60u);
  EXPECT_EQ(overrun->measured_ns, 250'000'000);
  EXPECT_FALSE(overrun->cooperative);
  runtime->run_lockstep(40);  // released again at 80 (no longer busy), published at 100
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 80u);
  EXPECT_EQ(latest_plan(*runtime).shifts, 0u);
}

TEST(DeadlineTest, LockstepExtraTimeWithinBudgetKeepsTheResult) {
  auto runtime = make_runtime(kLockstepGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  const std::size_t planner = *runtime->index_of("planner");
  runtime->inject_extra_execution_time(planner, 150'000'000, 1);
  runtime->run_lockstep(21);
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 0u);
  EXPECT_EQ(latest_plan(*runtime).shifts, 0u);
  EXPECT_EQ(runtime->health(planner).overruns, 0u);
  EXPECT_EQ(runtime->health(planner).last_exec_ns, 150'000'000);
}

TEST(DeadlineTest, CooperativeTimeoutUsesTheFallbackAndIsMarkedCooperative) {
  auto runtime = make_runtime(kLockstepGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(21);
  component_as<Planner>(*runtime, "planner").cooperative_timeout = true;  // the release at 40
  runtime->run_lockstep(40);                                                 // through tick 60
  EXPECT_EQ(latest_plan(*runtime).computed_at_tick, 20u);  // the previous plan, shifted once
  EXPECT_EQ(latest_plan(*runtime).shifts, 1u);
  const Event* overrun = component_as<EventSink>(*runtime, "supervisor").first(EventKind::deadline_overrun);
  ASSERT_NE(overrun, nullptr);
  EXPECT_TRUE(overrun->cooperative);
  EXPECT_EQ(runtime->health(*runtime->index_of("planner")).cycle_slips, 0u);
}

TEST(DeadlineTest, LeakyCounterEscalatesRepeatedOverrunsAndDrainsBack) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: hz5, divisor: 20}]
components:
  - {name: planner, type: planner, rate_group: hz5, budget_ms: 100, worker: true, overrun_limit: 3}
  - {name: supervisor, type: event_sink, rate_group: hz5, budget_ms: 1, events: true}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  const std::size_t planner = *runtime->index_of("planner");
  runtime->inject_extra_execution_time(planner, 150'000'000, 2);
  runtime->run_lockstep(40);
  EXPECT_EQ(runtime->health(planner).overruns, 2u);
  EXPECT_EQ(runtime->health(planner).overrun_level, 4u);
  EXPECT_TRUE(runtime->health(planner).persistent_overrun);
  EXPECT_EQ(runtime->health(planner).cycle_slips, 0u);  // 150 ms of a 200 ms period
  runtime->run_lockstep(20 * 4);
  EXPECT_EQ(runtime->health(planner).overrun_level, 0u);
  EXPECT_FALSE(runtime->health(planner).persistent_overrun);
  EXPECT_EQ(component_as<EventSink>(*runtime, "supervisor").count(EventKind::persistent_overrun), 1u);
}

TEST(DeadlineTest, LockstepJobThatReallyHangsIsBoundedByTheWaitLimit) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
lockstep_wait_limit_s: 0.05
rate_groups: [{name: hz20, divisor: 5}]
components:
  - {name: planner, type: planner, rate_group: hz20, budget_ms: 50, worker: true}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  auto& planner = component_as<Planner>(*runtime, "planner");
  planner.spin_ms = 300;  // wall time: longer than the lockstep wait limit
  runtime->run_lockstep(10);
  const ComponentHealth& health = runtime->health(0);
  EXPECT_EQ(health.overruns, 1u);
  EXPECT_EQ(health.cycle_slips, 1u);  // still running at the release at tick 5
  EXPECT_EQ(health.steps, 0u);
}

// Real time: 100 Hz base, a 20 Hz worker with its whole period as budget.
constexpr const char* kRealtimeGraph = R"(
base_rate_hz: 100
clock: monotonic
rate_groups: [{name: every_tick, divisor: 1}, {name: hz20, divisor: 5}]
components:
  - {name: src, type: tick_source, rate_group: every_tick, budget_ms: 5}
  - {name: planner, type: planner, rate_group: hz20, budget_ms: 50, worker: true}
  - {name: monitor, type: plan_monitor, rate_group: every_tick, budget_ms: 5}
connections:
  - {from: src.out, to: planner.in}
  - {from: planner.plan, to: monitor.plan}
)";

TEST(DeadlineTest, RealTimeWorkerStuckInALoopNeverStallsTheCycle) {
  auto runtime = make_runtime(kRealtimeGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  auto& planner = component_as<Planner>(*runtime, "planner");
  planner.spin_ms = 400;  // its first step spins 400 ms, ignoring its 50 ms deadline
  runtime->run_realtime(1.0);
  const RuntimeStats stats = runtime->stats();
  EXPECT_EQ(stats.ticks, 100u);
  // The cyclic thread never waited for the spinning step: no tick came near its 400 ms.
  EXPECT_LT(stats.max_tick_ns, 150'000'000);
  const ComponentHealth& health = runtime->health(*runtime->index_of("planner"));
  EXPECT_GE(health.overruns, 1u);
  EXPECT_GE(health.cycle_slips, 1u);
  EXPECT_GE(health.max_exec_ns, 400'000'000);  // the spin's true length, once it returned
  EXPECT_GT(health.steps, 5u);  // it came back after the spin
  EXPECT_GE(planner.steps_run.load(), health.steps + 1);  // the abandoned step ran but never counted
}

TEST(DeadlineTest, RealTimeWorkerSleepingPastItsBudgetGetsTheFallback) {
  auto runtime = make_runtime(kRealtimeGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  // Let a first plan out, so there is a plan to shift; then the next release sleeps 120 ms.
  runtime->run_realtime(0.12);
  runtime->inject_extra_execution_time(*runtime->index_of("planner"), 120'000'000, 1);
  runtime->run_realtime(0.5);
  EXPECT_GE(component_as<PlanMonitor>(*runtime, "monitor").max_shifts_seen, 1u);
  EXPECT_LT(runtime->stats().max_tick_ns, 100'000'000);
  EXPECT_GE(runtime->health(*runtime->index_of("planner")).overruns, 1u);
}

}  // namespace
}  // namespace hitch::rt::testing
