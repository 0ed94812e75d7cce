#include <gtest/gtest.h>

#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

// A 25 Hz planner (period 4 base ticks) watched by an event sink that runs every tick.
constexpr const char* kGraph = R"(
base_rate_hz: 100
rate_groups: [{name: every_tick, divisor: 1}, {name: hz25, divisor: 4}]
components:
  - {name: src, type: tick_source, rate_group: every_tick, budget_ms: 1}
  - {name: planner, type: planner, rate_group: hz25, budget_ms: 20}
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
connections:
  - {from: src.out, to: planner.in}
)";

constexpr std::uint64_t kPeriodTicks = 4;

TEST(WatchdogTest, CrashedComponentIsDetectedWithinOnePeriod) {
  auto runtime = make_runtime(kGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(10);
  component_as<Planner>(*runtime, "planner").fail = true;  // its release at tick 12 fails
  runtime->run_lockstep(10);
  const auto& supervisor = component_as<EventSink>(*runtime, "supervisor");
  const Event* error = supervisor.first(EventKind::component_error);
  const Event* expired = supervisor.first(EventKind::watchdog_expired);
  ASSERT_NE(error, nullptr);
  ASSERT_NE(expired, nullptr);
  EXPECT_EQ(error->tick, 12u);
  EXPECT_LE(expired->tick - error->tick, kPeriodTicks);
  EXPECT_TRUE(runtime->health(*runtime->index_of("planner")).watchdog_expired);
}

TEST(WatchdogTest, DisabledComponentIsDetectedWithinOnePeriod) {
  auto runtime = make_runtime(kGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(9);
  runtime->request_deactivate(*runtime->index_of("planner"));  // applied at tick 9
  runtime->run_lockstep(10);
  const Event* expired = component_as<EventSink>(*runtime, "supervisor").first(EventKind::watchdog_expired);
  ASSERT_NE(expired, nullptr);
  EXPECT_LE(expired->tick - 9, kPeriodTicks);
}

TEST(WatchdogTest, StuckWorkerIsDetectedWithinOnePeriodAndRecoveryIsReported) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: every_tick, divisor: 1}, {name: hz5, divisor: 20}]
components:
  - {name: planner, type: planner, rate_group: hz5, budget_ms: 200, worker: true}
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
)");
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(20);
  runtime->inject_extra_execution_time(*runtime->index_of("planner"), 450'000'000, 1);  // released at 20
  runtime->run_lockstep(100);
  const auto& supervisor = component_as<EventSink>(*runtime, "supervisor");
  const Event* expired = supervisor.first(EventKind::watchdog_expired);
  const Event* recovered = supervisor.first(EventKind::watchdog_recovered);
  ASSERT_NE(expired, nullptr);
  EXPECT_EQ(expired->tick, 40u);  // one period after the release that got stuck
  ASSERT_NE(recovered, nullptr);
  EXPECT_GT(recovered->tick, expired->tick);
  EXPECT_EQ(supervisor.count(EventKind::watchdog_expired), 1u);  // latched, not repeated per period
  EXPECT_FALSE(runtime->health(*runtime->index_of("planner")).watchdog_expired);
}

TEST(WatchdogTest, HealthyComponentsNeverExpire) {
  auto runtime = make_runtime(kGraph);
  ASSERT_TRUE(runtime && runtime->activate());
  runtime->run_lockstep(200);
  EXPECT_EQ(component_as<EventSink>(*runtime, "supervisor").count(EventKind::watchdog_expired), 0u);
}

}  // namespace
}  // namespace hitch::rt::testing
