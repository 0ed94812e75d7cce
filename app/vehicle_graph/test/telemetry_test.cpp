// The converters from the graph's port samples to the DDS samples.
#include "app/vehicle_graph/telemetry.hpp"

#include <gtest/gtest.h>

#include <string>

#include "contracts/supervisor/fault.hpp"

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

TEST(TelemetryTest, PlanSampleCopiesTheValidStepsOnlyAndCutsAtTheMessagesCapacity) {
  vehicle_ports::PlanSample plan;
  plan.valid = true;
  plan.steps = 3;
  plan.steering_rad = {0.1, -0.2, 0.3, 9.0};
  const hitch_msg_Plan p = plan_sample(plan, hitch_msg_PLAN_TRAILER, 2, 5, 17, 0.2);
  EXPECT_EQ(p.source, hitch_msg_PLAN_TRAILER);
  EXPECT_EQ(p.steps, 3u);
  EXPECT_DOUBLE_EQ(p.steer_rad[1], -0.2);
  EXPECT_EQ(p.steer_rad[3], 0.0);  // past the plan's steps nothing is copied
  EXPECT_EQ(p.solver_status, 2u);
  EXPECT_EQ(p.sample, 17u);
  EXPECT_DOUBLE_EQ(p.step_s, 0.2);
  plan.steps = 1000;  // a corrupt count never reads past either array
  EXPECT_LE(plan_sample(plan, hitch_msg_PLAN_TRACTOR, 0, 0, 0, 0.2).steps, vehicle_ports::kMaxPlan);
  plan.valid = false;
  EXPECT_EQ(plan_sample(plan, hitch_msg_PLAN_TRACTOR, 0, 0, 0, 0.2).steps, 0u);
}

TEST(TelemetryTest, ControlCommandCarriesWhatWasSentTheErrorsAndTheSolvesByBody) {
  vehicle_ports::ActuatorCommandSample sent;
  sent.tractor_steer_rad = 0.05;
  sent.trailer_steer_rad = -0.02;
  sent.speed_setpoint_mps = 1.1;
  SolveTimes solves;
  solves.us = {1500, 2500};
  solves.status = {0, 3};
  const hitch_msg_ControlCommand c = control_command_sample(sent, {0.03, 0.04}, solves, 42, 9);
  EXPECT_DOUBLE_EQ(c.tractor_steer_rad, 0.05);
  EXPECT_DOUBLE_EQ(c.trailer_steer_rad, -0.02);
  EXPECT_DOUBLE_EQ(c.speed_mps, 1.1);
  EXPECT_DOUBLE_EQ(c.tractor_tracking_error_m, 0.03);
  EXPECT_DOUBLE_EQ(c.trailer_tracking_error_m, 0.04);
  EXPECT_EQ(c.tractor_solve_us, 1500u);
  EXPECT_EQ(c.trailer_solve_us, 2500u);
  EXPECT_EQ(c.trailer_solver_status, 3u);
  EXPECT_EQ(c.stamp_ns, 42);
  EXPECT_EQ(c.sample, 9u);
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
