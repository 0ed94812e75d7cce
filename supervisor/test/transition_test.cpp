// Every transition of the supervisor, table-driven: a healthy run, then one fault injected in
// simulated time; the expected mode must be reached and the fault raised within its budget
// (hil-interface.md's detection budgets where it has one).
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

struct TransitionCase {
  std::string name;
  std::function<void(SupervisorConfig&)> configure;
  std::function<void(SimVehicle&, double t0_s)> inject;
  Mode expected_mode;
  Fault expected_fault;
  double budget_s;  // from the injection to the fault's event and the mode
};

SupervisorConfig with_component(SupervisorConfig c, FaultAction action = FaultAction::kSafeStop) {
  c.health.components.push_back(HealthComponentConfig{"tractor_nmpc", 0.2, 0.5, action});
  return c;
}

std::vector<TransitionCase> cases() {
  const auto none = [](SupervisorConfig&) {};
  return {
      {"GpsDropoutOver0_2sDecentralizes", none,
       [](SimVehicle& s, double) { s.gps_silent[0] = true; }, Mode::kDecentralized, Fault::kGpsDropout, 0.5},
      {"GpsDropoutOver3_5sSafeStops", none,
       [](SimVehicle& s, double) { s.gps_silent = {true, true}; }, Mode::kSafeStop, Fault::kGpsLost, 3.8},
      {"PositionUncertaintyOver0_13mSafeStops", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) {
           in.estimator.dead_reckoning = true;
           in.estimator.tractor_position_drms_m = 0.4;
         };
       },
       Mode::kSafeStop, Fault::kPositionUncertainty, 0.05},
      {"GpsFloatFixDecentralizes", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.gps[1].quality = contracts::FixQuality::kRtkFloat; };
       },
       Mode::kDecentralized, Fault::kGpsDegraded, 0.3},
      {"GpsJumpRejectedDecentralizesWhenThePolicySaysSo",
       [](SupervisorConfig& c) { c.faults[static_cast<std::size_t>(index_of(Fault::kGpsJump))].action = FaultAction::kDecentralized; },
       [](SimVehicle& s, double t0) {
         s.fault = [t0](SupervisorInputs& in, double t) { in.gps[0].jump_rejected = t < t0 + 0.015; };
       },
       Mode::kDecentralized, Fault::kGpsJump, 0.05},
      {"SolverOverrunsDecentralizeWithin3Samples", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.solvers[0].overrun = true; }; },
       Mode::kDecentralized, Fault::kSolverOverrun, 3 * SimVehicle::kControlPeriod},
      {"SolverTimeoutsCountAsOverruns", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.solvers[1].status = contracts::SolveStatus::kTimeout; };
       },
       Mode::kDecentralized, Fault::kSolverOverrun, 3 * SimVehicle::kControlPeriod},
      {"PersistentOverrunsEscalatedByPolicySafeStopInDecentralized",
       [](SupervisorConfig& c) { c.faults[static_cast<std::size_t>(index_of(Fault::kSolverOverrun))].action = FaultAction::kEscalate; },
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.solvers[0].overrun = true; }; },
       Mode::kSafeStop, Fault::kSolverOverrun, 7 * SimVehicle::kControlPeriod},
      {"SolverNonFiniteResultDecentralizesInOneSample", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.solvers[0].status = contracts::SolveStatus::kNonFiniteResult; };
       },
       Mode::kDecentralized, Fault::kSolverStatus, SimVehicle::kControlPeriod},
      {"SolverMaxIterations3In10Decentralizes", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.solvers[1].status = contracts::SolveStatus::kMaxIterations; };
       },
       Mode::kDecentralized, Fault::kSolverStatus, 3 * SimVehicle::kControlPeriod},
      {"InfeasibleSolveInDecentralizedSafeStops",
       [](SupervisorConfig& c) { c.nominal_mode = Mode::kDecentralized; },
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.solvers[0].status = contracts::SolveStatus::kInfeasible; };
       },
       Mode::kSafeStop, Fault::kSolverStatus, SimVehicle::kControlPeriod},
      {"NanSpeedDecentralizesWithinOneControlSample", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.measured.speed_mps = NAN; }; },
       Mode::kDecentralized, Fault::kNonFiniteInput, SimVehicle::kControlPeriod},
      {"NanSpeedPastItsRideThroughSafeStops", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.measured.speed_mps = NAN; }; },
       Mode::kSafeStop, Fault::kNonFiniteInput, 1.05 + 2 * SimVehicle::kDt},
      {"NanTrackingErrorPastItsRideThroughSafeStops", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.tracking_error_m[1] = NAN; }; },
       Mode::kSafeStop, Fault::kNonFiniteInput, 1.05 + 2 * SimVehicle::kDt},
      {"CommandBeyondBoundDecentralizes", none,
       [](SimVehicle& s, double) { s.tractor_steer_cmd_rad = 1.0; }, Mode::kDecentralized,
       Fault::kCommandOutOfBounds, SimVehicle::kControlPeriod},
      {"StuckTrailerActuatorSafeStopsWithin1sOf2Degrees", none,
       [](SimVehicle& s, double t0) {
         s.trailer_actuator_stuck = true;
         // The command ramps away at 0.1 rad/s: it differs by 2 degrees after 0.35 s.
         s.fault = [t0](SupervisorInputs& in, double t) { in.commands.trailer_steering_rad = 0.1 * (t - t0); };
       },
       Mode::kSafeStop, Fault::kActuatorMismatch, 0.35 + 1.0},
      {"StuckTractorActuatorSafeStopsWithin1sOf2Degrees", none,
       [](SimVehicle& s, double t0) {
         s.tractor_actuator_stuck = true;
         s.fault = [t0](SupervisorInputs& in, double t) { in.commands.tractor_steering_rad = -0.1 * (t - t0); };
       },
       Mode::kSafeStop, Fault::kActuatorMismatch, 0.35 + 1.0},
      {"HitchAngleBeyondJackknifeLimitSafeStops", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.measured.hitch_angle_rad = 0.9; }; },
       Mode::kSafeStop, Fault::kJackknife, 0.3},
      {"TrackingErrorBeyondCorridorSafeStops", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.tracking_error_m[0] = 0.9; }; },
       Mode::kSafeStop, Fault::kTrackingCorridor, SimVehicle::kControlPeriod},
      {"SpeedAboveLimitSafeStops", none,
       [](SimVehicle& s, double) {
         s.ignore_speed_limit = true;
         s.speed_setpoint_mps = 2.2;
       },
       Mode::kSafeStop, Fault::kOverspeed, 1.0 + 2.0 + 0.1},
      {"ComponentHeartbeatStopSafeStopsWithinPeriodPlus0_2s", [](SupervisorConfig& c) { c = with_component(c); },
       [](SimVehicle& s, double) {
         const std::uint64_t frozen = s.inputs.components[0].health.steps;
         s.fault = [frozen](SupervisorInputs& in, double) { in.components[0].health.steps = frozen; };
       },
       Mode::kSafeStop, Fault::kWatchdog, 0.2 + 0.2},
      {"ComponentErrorSafeStops", [](SupervisorConfig& c) { c = with_component(c); },
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.components[0].health.state = rt::LifecycleState::error; };
       },
       Mode::kSafeStop, Fault::kComponentError, 0.05},
      {"StaleComponentInputTakesTheComponentsAction",
       [](SupervisorConfig& c) { c = with_component(c, FaultAction::kDecentralized); },
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.components[0].newest_input_age_s = 0.8; };
       },
       Mode::kDecentralized, Fault::kStaleInput, 0.05},
      {"MissingHealthInputIsAFault", [](SupervisorConfig& c) { c = with_component(c); },
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.components[0].present = false; }; },
       Mode::kSafeStop, Fault::kHealthMissing, 0.2 + 0.2},
      {"CanBusOffDecentralizesAtOnce", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.can.bus_off = true; }; },
       Mode::kDecentralized, Fault::kCanBusOff, SimVehicle::kDt},
      {"CanBusOffPast0_18sSafeStopsWithin0_2s", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.can.bus_off = true; }; },
       Mode::kSafeStop, Fault::kCanBusOff, 0.2},
      {"CanRestartBudgetSpentSafeStopsAtOnce", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) {
           in.can.bus_off = true;
           in.can.bus_off_gave_up = true;
         };
       },
       Mode::kSafeStop, Fault::kCanBusOff, SimVehicle::kDt},
      {"CanLinkDownSafeStopsWithin0_2s", none,
       [](SimVehicle& s, double) { s.fault = [](SupervisorInputs& in, double) { in.can.link_down = true; }; },
       Mode::kSafeStop, Fault::kCanLinkDown, 0.2},
      // A cut cable at the controller: error-passive, never bus-off; the queue fills and
      // every command send is refused while the actuators brake on their 200 ms timeout.
      {"CanRefusedSendStreakSafeStopsWithin0_2s", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) {
           in.can.error_passive = true;
           in.can.refused_send_streak = 10;
         };
       },
       Mode::kSafeStop, Fault::kCanSendRefused, 0.2},
      {"CanMessageLossSafeStopsWithin0_5s",
       [](SupervisorConfig& c) { c.can.messages.push_back(CanMessageConfig{"SteeringReport", 0.3, FaultAction::kSafeStop}); },
       [](SimVehicle& s, double t0) {
         s.fault = [t0](SupervisorInputs& in, double t) { in.can.messages[0].age_s = 0.01 + (t - t0); };
       },
       Mode::kSafeStop, Fault::kCanMessageLost, 0.5},
      {"EstimatorFailureSafeStops", none,
       [](SimVehicle& s, double) {
         s.fault = [](SupervisorInputs& in, double) { in.estimator.status = EstimatorStatus::kSolverFailed; };
       },
       Mode::kSafeStop, Fault::kEstimatorFailed, 0.4 + SimVehicle::kControlPeriod},
      {"EstimatorHeartbeatStopSafeStops", none,
       [](SimVehicle& s, double) {
         const std::uint64_t frozen = s.inputs.estimator.heartbeat;
         s.fault = [frozen](SupervisorInputs& in, double) { in.estimator.heartbeat = frozen; };
       },
       Mode::kSafeStop, Fault::kEstimatorFailed, 0.5 + 0.4 + SimVehicle::kControlPeriod},
  };
}

class SupervisorTransitionTest : public ::testing::TestWithParam<TransitionCase> {};

TEST_P(SupervisorTransitionTest, ReachesModeWithinBudget) {
  const TransitionCase& c = GetParam();
  SupervisorConfig config;
  c.configure(config);
  SimVehicle sim(config);
  sim.engage();
  sim.run(5.0);
  ASSERT_EQ(sim.output.mode, config.nominal_mode) << "healthy run left the nominal mode";
  ASSERT_TRUE(sim.output.held_faults.none()) << "healthy run raised " << sim.output.held_faults;

  const double t0_s = sim.t_s;
  c.inject(sim, t0_s);
  const double reached_s = sim.run(c.budget_s + 2.0, [&](const SupervisorOutput& o) { return o.mode == c.expected_mode; });
  ASSERT_GE(reached_s, 0.0) << "never reached " << to_string(c.expected_mode) << ", mode " << to_string(sim.output.mode);
  EXPECT_LE(reached_s - t0_s, c.budget_s + 1e-9);

  const SupervisorEvent* raised = sim.first_event(SupervisorEventKind::kFaultRaised, c.expected_fault);
  ASSERT_NE(raised, nullptr) << to_string(c.expected_fault) << " was not raised";
  EXPECT_LE(raised->t_s - t0_s, c.budget_s + 1e-9);
  RecordProperty("detection_latency_s", std::to_string(raised->t_s - t0_s));
  RecordProperty("mode_latency_s", std::to_string(reached_s - t0_s));
  EXPECT_STREQ(raised->monitor, monitor_name(c.expected_fault));
  const SupervisorEvent* change = sim.first_mode_change(c.expected_mode);
  ASSERT_NE(change, nullptr);
  EXPECT_EQ(change->t_s, reached_s);
  EXPECT_TRUE(change->has_fault);
}

INSTANTIATE_TEST_SUITE_P(Table, SupervisorTransitionTest, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<TransitionCase>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace hitch::supervisor::test

namespace hitch::supervisor::test {
namespace {

TEST(SupervisorCanLinkTest, ErrorPassiveAloneIsReportedAndKeepsTheMode) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) { in.can.error_passive = true; };
  sim.run(1.0);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  EXPECT_NE(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kCanErrorPassive), nullptr);
}

TEST(SupervisorCanLinkTest, ShortRefusedStreakRaisesNothing) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) { in.can.refused_send_streak = 9; };
  sim.run(1.0);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kCanSendRefused), nullptr);
}

}  // namespace
}  // namespace hitch::supervisor::test
