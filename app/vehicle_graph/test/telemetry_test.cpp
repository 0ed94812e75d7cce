// The converters from the loop's types to the DDS samples.
#include "app/vehicle_graph/telemetry.hpp"

#include <gtest/gtest.h>

#include <string>

#include "supervisor/fault.hpp"

namespace hitch::vehicle_graph {
namespace {

TEST(TelemetryTest, ShiftedPlanDropsTheAppliedInputAndAdvancesOneStep) {
  hitch_msg_Plan plan{};
  plan.steps = 3;
  plan.step_s = 0.2;
  plan.sample = 7;
  plan.stamp_ns = 1'000'000'000;
  plan.steer_rad[0] = 0.1;
  plan.steer_rad[1] = 0.2;
  plan.steer_rad[2] = 0.3;
  shift_plan(plan);
  EXPECT_DOUBLE_EQ(plan.steer_rad[0], 0.2);
  EXPECT_DOUBLE_EQ(plan.steer_rad[1], 0.3);
  EXPECT_DOUBLE_EQ(plan.steer_rad[2], 0.3);  // the last input is held
  EXPECT_EQ(plan.sample, 8u);
  EXPECT_EQ(plan.stamp_ns, 1'200'000'000);
}

TEST(TelemetryTest, SupervisorStatusListsHeldFaultsWithTheirMonitor) {
  supervisor::SupervisorOutput out;
  out.mode = supervisor::Mode::kSafeStop;
  out.held_faults.set(static_cast<std::size_t>(supervisor::index_of(supervisor::Fault::kGpsDropout)));
  out.latched_faults.set(static_cast<std::size_t>(supervisor::index_of(supervisor::Fault::kGpsDropout)));
  const auto s = supervisor_status_sample(out, 42);
  EXPECT_EQ(std::string(s.mode), "SAFE_STOP");
  ASSERT_EQ(s.active_fault_count, 1u);
  EXPECT_EQ(std::string(s.active_faults[0]), "gps_dropout");
  EXPECT_EQ(std::string(s.reasons[0]), std::string(supervisor::monitor_name(supervisor::Fault::kGpsDropout)) + ", latched, clearing");
  EXPECT_TRUE(s.engaged);
  EXPECT_FALSE(s.standby_stop_active);
  EXPECT_EQ(s.source, hitch_msg_SUPERVISOR_GRAPH);  // the key that keeps it apart from the standby's
}

TEST(TelemetryTest, HealthReportCarriesTheHeartbeatAndOverruns) {
  rt::ComponentHealth h;
  h.state = rt::LifecycleState::active;
  h.steps = 99;
  h.overruns = 3;
  h.cycle_slips = 2;
  h.last_exec_ns = 1500;
  h.max_exec_ns = 9000;
  const auto r = health_report_sample("controller", h, 200'000'000, 5);
  EXPECT_EQ(std::string(r.component), "controller");
  EXPECT_EQ(r.heartbeat, 99u);
  EXPECT_EQ(r.overruns, 3u);
  EXPECT_EQ(r.cycle_slips, 2u);
  EXPECT_EQ(r.exec_max_ns, 9000);
  EXPECT_EQ(r.period_ns, 200'000'000);
  EXPECT_EQ(r.lifecycle_state, static_cast<std::uint8_t>(rt::LifecycleState::active));
}

TEST(TelemetryTest, RuntimeOverrunEventNamesTheComponentAndTheTime) {
  rt::Event e;
  e.kind = rt::EventKind::deadline_overrun;
  e.time_ns = 77;
  e.measured_ns = 123'400'000;
  const auto s = runtime_event_sample(e, "controller");
  EXPECT_EQ(std::string(s.text), "deadline_overrun controller 123.400 ms");
  EXPECT_EQ(std::string(s.source), "controller");
  EXPECT_EQ(s.severity, hitch_msg_EVENT_WARNING);
  EXPECT_EQ(s.stamp_ns, 77);
}

TEST(TelemetryTest, ModeChangeToSafeStopIsCritical) {
  supervisor::SupervisorEvent e;
  e.kind = supervisor::SupervisorEventKind::kModeChange;
  e.from = supervisor::Mode::kCooperative;
  e.to = supervisor::Mode::kSafeStop;
  e.reason = "gps_dropout";
  const auto s = supervisor_event_sample(e, 5);
  EXPECT_EQ(std::string(s.text), "mode COOPERATIVE -> SAFE_STOP: gps_dropout");
  EXPECT_EQ(s.severity, hitch_msg_EVENT_CRITICAL);
}

}  // namespace
}  // namespace hitch::vehicle_graph
