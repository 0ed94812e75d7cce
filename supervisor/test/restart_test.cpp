// Restarting a crashed controller (restart_budget.hpp, Supervisor::request_restart) and the
// watchdog's policy while it is down, in simulated time: the restart and its refusal past the
// budget are events; a controller's watchdog rides through in DECENTRALIZED for 1 s and the
// supervisor returns to the nominal mode once it beats again; a controller that stays down is a
// safe stop after that second; the estimator's watchdog still stops at once.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {
// Named: a unity build merges this file with the other supervisor tests.
namespace restart_test {

TEST(RestartBudgetTest, GrantsUpToTheLimitWithinTheWindowAndAgainOnceTheOldestLeftIt) {
  const RestartConfig config{3, 60.0};
  RestartBudget budget;
  struct Row {
    double t_s;
    bool granted;
  };
  const Row rows[] = {{10.0, true}, {20.0, true}, {30.0, true}, {40.0, false}, {69.9, false}, {70.1, true},
                      {75.0, false}, {80.1, true}, {90.1, true}, {100.0, false}};
  for (const Row& r : rows) EXPECT_EQ(budget.grant(config, r.t_s), r.granted) << "at " << r.t_s << " s";
  EXPECT_EQ(budget.granted(), 6);
  RestartBudget never;
  EXPECT_FALSE(never.grant(RestartConfig{0, 60.0}, 1.0));
}

SupervisorConfig with_controller_health() {
  SupervisorConfig config;
  config.health.components = {{"estimator", SimVehicle::kControlPeriod, 0.0, FaultAction::kSafeStop},
                              {"controller", SimVehicle::kControlPeriod, 0.0, FaultAction::kSafeStop}};
  config.restart = {2, 60.0};
  return config;
}

int count(const SimVehicle& sim, SupervisorEventKind kind, const char* reason) {
  int n = 0;
  for (const auto& e : sim.events) n += e.kind == kind && std::strcmp(e.reason, reason) == 0 ? 1 : 0;
  return n;
}

TEST(ComponentRestartTest, RestartsAreEventsAndOneBeyondTheBudgetIsRefused) {
  SimVehicle sim(with_controller_health());
  sim.engage();
  sim.run(1.0);
  EXPECT_TRUE(sim.supervisor().request_restart(0, "cooperative_tractor", "watchdog", sim.t_s));
  EXPECT_TRUE(sim.supervisor().request_restart(0, "cooperative_tractor", "watchdog", sim.t_s + 1.0));
  EXPECT_FALSE(sim.supervisor().request_restart(0, "cooperative_tractor", "watchdog", sim.t_s + 2.0));
  EXPECT_TRUE(sim.supervisor().request_restart(1, "cooperative_trailer", "watchdog", sim.t_s + 2.0));  // its own budget
  EXPECT_FALSE(sim.supervisor().request_restart(99, "unknown", "watchdog", sim.t_s + 2.0));
  sim.run(0.1);
  EXPECT_EQ(count(sim, SupervisorEventKind::kComponentRestart, "watchdog"), 3);
  EXPECT_EQ(count(sim, SupervisorEventKind::kRequestRefused, "restart_limit"), 2);
  for (const auto& e : sim.events) {
    if (e.kind != SupervisorEventKind::kComponentRestart) continue;
    EXPECT_STREQ(e.monitor, "health_monitor");
    EXPECT_DOUBLE_EQ(e.threshold, 2.0);
  }
}

struct DownCase {
  const char* name;
  const char* component;  // whose heartbeat stops
  double down_s;          // for how long
  Mode degraded;          // the mode while it is down
  bool stops;
};

class ComponentDownTest : public ::testing::TestWithParam<DownCase> {};

TEST_P(ComponentDownTest, ControllerRidesThroughItsRestartAndTheEstimatorStops) {
  const DownCase& c = GetParam();
  const SupervisorConfig config = with_controller_health();
  SimVehicle sim(config);
  sim.engage();
  sim.run(5.0);
  ASSERT_EQ(sim.output.mode, config.nominal_mode);
  const std::size_t index = std::strcmp(c.component, "estimator") == 0 ? 0 : 1;
  const double t0_s = sim.t_s;
  std::uint64_t frozen = 0;
  bool have_frozen = false;
  sim.fault = [&](SupervisorInputs& in, double t) {
    auto& steps = in.components[index].health.steps;
    if (t >= t0_s + c.down_s) return;
    if (!have_frozen) frozen = steps, have_frozen = true;
    steps = frozen;
  };
  sim.run(c.down_s + 0.05);
  const SupervisorEvent* raised = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kWatchdog);
  ASSERT_NE(raised, nullptr);
  EXPECT_STREQ(raised->subject, c.component);
  EXPECT_LE(raised->t_s - t0_s, SimVehicle::kControlPeriod + 0.2 + 1e-9);  // the crash's budget
  sim.run(5.0);
  if (c.stops) {
    EXPECT_TRUE(sim.output.mode == Mode::kSafeStop || sim.output.mode == Mode::kStopped) << to_string(sim.output.mode);
    EXPECT_EQ(sim.first_mode_change(Mode::kDecentralized) == nullptr, c.degraded != Mode::kDecentralized);
  } else {
    EXPECT_NE(sim.first_mode_change(c.degraded), nullptr);
    EXPECT_EQ(sim.first_mode_change(Mode::kSafeStop), nullptr);
    EXPECT_EQ(sim.output.mode, config.nominal_mode) << "no recovery after the controller beats again";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Watchdog, ComponentDownTest,
    ::testing::Values(DownCase{"ControllerDown0_5sRidesThrough", "controller", 0.5, Mode::kDecentralized, false},
                      DownCase{"ControllerDown1sRidesThrough", "controller", 1.0, Mode::kDecentralized, false},
                      DownCase{"ControllerDown2sStops", "controller", 2.0, Mode::kDecentralized, true},
                      DownCase{"EstimatorDownStopsAtOnce", "estimator", 0.5, Mode::kSafeStop, true}),
    [](const ::testing::TestParamInfo<DownCase>& param_info) { return std::string(param_info.param.name); });

}  // namespace restart_test
}  // namespace
}  // namespace hitch::supervisor::test
