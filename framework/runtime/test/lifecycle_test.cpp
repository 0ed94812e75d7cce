#include <gtest/gtest.h>

#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

TEST(LifecycleTest, FollowsConfigureActivateDeactivate) {
  TickSource source;
  EXPECT_EQ(source.state(), LifecycleState::unconfigured);
  EXPECT_EQ(source.activate(), ReturnCode::error);  // not configured yet
  ASSERT_EQ(source.configure(YAML::Node(), 0), ReturnCode::ok);
  EXPECT_EQ(source.state(), LifecycleState::inactive);
  ASSERT_EQ(source.activate(), ReturnCode::ok);
  EXPECT_EQ(source.state(), LifecycleState::active);
  ASSERT_EQ(source.deactivate(), ReturnCode::ok);
  EXPECT_EQ(source.state(), LifecycleState::inactive);
}

TEST(LifecycleTest, StepIsRefusedUnlessActive) {
  TickSource source;
  source.configure(YAML::Node(), 0);
  EXPECT_EQ(source.run_step(StepContext{}), ReturnCode::error);
  EXPECT_FALSE(source.out.written());
}

TEST(LifecycleTest, StepErrorEntersErrorStateAndRecoverReturnsToInactive) {
  Planner planner;
  planner.configure(YAML::Node(), 0);
  planner.activate();
  planner.fail = true;
  EXPECT_EQ(planner.run_step(StepContext{}), ReturnCode::error);
  EXPECT_EQ(planner.state(), LifecycleState::error);
  EXPECT_EQ(planner.run_step(StepContext{}), ReturnCode::error);
  EXPECT_EQ(planner.steps_run.load(), 1u);  // not stepped in the error state
  ASSERT_EQ(planner.recover(), ReturnCode::ok);
  EXPECT_EQ(planner.state(), LifecycleState::inactive);
}

TEST(LifecycleTest, FailedActivationEntersErrorState) {
  Picky picky;
  ASSERT_EQ(picky.configure(YAML::Load("{fail_activate: true}"), 0), ReturnCode::ok);
  EXPECT_EQ(picky.activate(), ReturnCode::error);
  EXPECT_EQ(picky.state(), LifecycleState::error);
}

TEST(RuntimeLifecycleTest, RecoverRequestBringsAFailedComponentBack) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: src, type: tick_source, rate_group: all, budget_ms: 5}
  - {name: planner, type: planner, rate_group: all, budget_ms: 5}
connections: [{from: src.out, to: planner.in}]
)");
  ASSERT_TRUE(runtime);
  ASSERT_TRUE(runtime->activate());
  const std::size_t planner_index = *runtime->index_of("planner");
  auto& planner = component_as<Planner>(*runtime, "planner");
  runtime->run_lockstep(3);
  planner.fail = true;
  runtime->run_lockstep(3);
  EXPECT_EQ(planner.state(), LifecycleState::error);
  EXPECT_EQ(runtime->health(planner_index).errors, 1u);
  runtime->request_recover(planner_index);
  runtime->run_lockstep(3);
  EXPECT_EQ(planner.state(), LifecycleState::active);
  Plan plan;
  planner.plan.read_latest(plan);
  EXPECT_EQ(plan.computed_at_tick, 8u);
}

TEST(RuntimeLifecycleTest, RefusedActivationIsReported) {
  auto runtime = make_runtime(R"(
base_rate_hz: 100
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: picky, type: picky, rate_group: all, budget_ms: 5, parameters: {fail_activate: true}}
)");
  ASSERT_TRUE(runtime);
  EXPECT_FALSE(runtime->activate());
  ASSERT_EQ(runtime->warnings().size(), 1u);
  EXPECT_EQ(runtime->warnings()[0], "component 'picky' refused to activate");
}

}  // namespace
}  // namespace hitch::rt::testing
