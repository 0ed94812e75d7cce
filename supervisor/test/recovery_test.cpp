// Recovery: hold time (hysteresis), operator resume, latching and acknowledgement,
// simultaneous faults resolved by severity, and the safe stop's reporting.
#include <gtest/gtest.h>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

TEST(SupervisorRecoveryTest, HealthyRunOverCurvesRaisesNoFault) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  // Weave: the command offset swings the tractor, so steering, hitch angle and yaw all move.
  for (int k = 0; k < 300; ++k) {
    sim.tractor_steer_cmd_rad = 0.15 * std::sin(0.5 * sim.t_s);
    sim.run(SimVehicle::kControlPeriod);
  }
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  for (const auto& e : sim.events) {
    EXPECT_NE(e.kind, SupervisorEventKind::kFaultRaised) << to_string(e.fault) << " at " << e.t_s;
  }
}

TEST(SupervisorRecoveryTest, SlipPatchIsNotAStuckSpeedSensor) {
  SimVehicle sim(SupervisorConfig{});
  sim.mu = 0.7;  // the scenarios' slip patches: the ground speed is 70 % of the wheel speed
  sim.engage();
  sim.run(30.0);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck), nullptr);
}

// A fault without a hold time of its own is held for the top-level hold_s.
SupervisorConfig dropout_inherits_hold() {
  SupervisorConfig config;
  config.faults[static_cast<std::size_t>(index_of(Fault::kGpsDropout))].hold_s = kInheritHold;
  return config;
}

TEST(SupervisorRecoveryTest, ReturnsToNominalOnlyAfterTheCauseClearedForHoldTime) {
  SimVehicle sim(dropout_inherits_hold());
  sim.engage();
  sim.run(2.0);
  sim.gps_silent[0] = true;
  sim.run(1.0);
  ASSERT_EQ(sim.output.mode, Mode::kDecentralized);
  EXPECT_DOUBLE_EQ(sim.output.speed_limit_mps, 0.5);
  sim.gps_silent[0] = false;
  const double back_s = sim.run(10.0, [](const SupervisorOutput& o) { return o.mode == Mode::kCooperative; });
  const SupervisorEvent* cleared = sim.first_event(SupervisorEventKind::kFaultCleared, Fault::kGpsDropout);
  ASSERT_NE(cleared, nullptr);
  ASSERT_GE(back_s, 0.0);
  EXPECT_NEAR(back_s - cleared->t_s, 3.0, 0.011);
  EXPECT_STREQ(sim.output.reason, "recovered");
}

TEST(SupervisorRecoveryTest, AFaultThatReturnsWithinHoldTimeKeepsTheDegradedMode) {
  SimVehicle sim(dropout_inherits_hold());
  sim.engage();
  sim.run(2.0);
  // Dropouts of 0.5 s every 2 s: the cause never stays away for 3 s.
  sim.fault = [](SupervisorInputs& in, double t) {
    if (std::fmod(t, 2.0) < 0.5) in.gps[1].fix_age_s = std::fmod(t, 2.0) + 0.05;
  };
  sim.run(1.0);
  ASSERT_EQ(sim.output.mode, Mode::kDecentralized);
  EXPECT_LT(sim.run(12.0, [](const SupervisorOutput& o) { return o.mode != Mode::kDecentralized; }), 0.0);
}

TEST(SupervisorRecoveryTest, SafeStopEndsStoppedAndStaysUntilResume) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  // A bus-off past its ride-through (0.18 s): the actuators hold and brake at 0.2 s.
  sim.fault = [](SupervisorInputs& in, double) { in.can.bus_off = true; };
  sim.run(0.3);
  ASSERT_EQ(sim.output.mode, Mode::kSafeStop);
  sim.fault = nullptr;
  ASSERT_GE(sim.run(6.0, [](const SupervisorOutput& o) { return o.mode == Mode::kStopped; }), 0.0);
  sim.run(10.0);  // the cause is long gone, but leaving STOPPED needs the operator
  EXPECT_EQ(sim.output.mode, Mode::kStopped);
  EXPECT_TRUE(sim.output.held_faults.none());
  sim.inputs.operator_input.resume = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  EXPECT_STREQ(sim.output.reason, "resumed");
}

TEST(SupervisorRecoveryTest, ResumeIsRefusedWhileTheCauseIsHeld) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) { in.can.bus_off = true; };
  sim.run(0.5);
  sim.inputs.operator_input.resume = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kSafeStop);
  ASSERT_FALSE(sim.events.empty());
  bool refused = false;
  for (const auto& e : sim.events) refused = refused || (e.kind == SupervisorEventKind::kRequestRefused && e.fault == Fault::kCanBusOff);
  EXPECT_TRUE(refused);
}

TEST(SupervisorRecoveryTest, WithoutResumeRequiredSafeStopEndsOnItsOwnAfterHoldTime) {
  SupervisorConfig config;
  config.resume_required = false;
  SimVehicle sim(config);
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) { in.can.bus_off = true; };
  sim.run(0.3);
  ASSERT_EQ(sim.output.mode, Mode::kSafeStop);
  sim.fault = nullptr;
  const double back_s = sim.run(5.0, [](const SupervisorOutput& o) { return o.mode == Mode::kCooperative; });
  ASSERT_GE(back_s, 0.0);
  const SupervisorEvent* cleared = sim.first_event(SupervisorEventKind::kFaultCleared, Fault::kCanBusOff);
  ASSERT_NE(cleared, nullptr);
  const double hold_s = config.faults[static_cast<std::size_t>(index_of(Fault::kCanBusOff))].hold_or(config.hold_s);
  EXPECT_NEAR(back_s - cleared->t_s, hold_s, 0.011);
}

// The CAN driver's restart budget spent is a bus that keeps failing: the stop latches for an
// operator, where a bus-off within the budget recovers by itself (above).
TEST(SupervisorRecoveryTest, SpentCanRestartBudgetLatchesUntilAcknowledged) {
  SupervisorConfig config;
  config.resume_required = false;
  SimVehicle sim(config);
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) {
    in.can.bus_off = true;
    in.can.bus_off_gave_up = true;
    in.can.bus_off_restarts = 16;
  };
  sim.run(0.05);
  EXPECT_EQ(sim.output.mode, Mode::kSafeStop);
  EXPECT_STREQ(sim.output.reason, "can_bus_off");
  sim.fault = nullptr;
  EXPECT_LT(sim.run(5.0, [](const SupervisorOutput& o) { return o.mode == Mode::kCooperative; }), 0.0)
      << "a spent restart budget must not recover by itself";
  EXPECT_TRUE(sim.output.latched_faults.test(index_of(Fault::kCanBusOff)));
  sim.inputs.operator_input.acknowledge = true;
  sim.step();
  EXPECT_FALSE(sim.output.latched_faults.test(index_of(Fault::kCanBusOff)));
  EXPECT_GE(sim.run(3.0, [](const SupervisorOutput& o) { return o.mode == Mode::kCooperative; }), 0.0);
}

TEST(SupervisorRecoveryTest, ActuatorFaultLatchesUntilAcknowledgedAfterItsCauseIsGone) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.trailer_actuator_stuck = true;
  sim.fault = [](SupervisorInputs& in, double) { in.commands.trailer_steering_rad = 0.1; };
  sim.run(2.0);
  ASSERT_TRUE(sim.output.latched_faults.test(index_of(Fault::kActuatorMismatch)));
  ASSERT_GE(sim.run(6.0, [](const SupervisorOutput& o) { return o.mode == Mode::kStopped; }), 0.0);

  // Acknowledging while the actuator is still stuck does not clear the latch: STOPPED holds
  // the steering at its stuck angle, so release the plant first and see the latch survive it.
  sim.trailer_actuator_stuck = false;
  sim.fault = nullptr;
  sim.run(5.0);
  EXPECT_TRUE(sim.output.latched_faults.test(index_of(Fault::kActuatorMismatch)));
  sim.inputs.operator_input.resume = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kStopped) << "a latched fault must block the resume";

  sim.inputs.operator_input.acknowledge = true;
  sim.step();
  EXPECT_FALSE(sim.output.latched_faults.test(index_of(Fault::kActuatorMismatch)));
  sim.inputs.operator_input.resume = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
}

TEST(SupervisorRecoveryTest, AcknowledgeIsRefusedWhileTheLatchedCauseIsActive) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  // The trailer steers to 0.1 rad and sticks there; the safe stop then commands it straight.
  sim.fault = [](SupervisorInputs& in, double) { in.commands.trailer_steering_rad = 0.1; };
  sim.run(1.0);
  sim.trailer_actuator_stuck = true;
  sim.fault = nullptr;
  sim.run(1.5);
  ASSERT_EQ(sim.output.mode, Mode::kSafeStop);
  ASSERT_TRUE(sim.output.active_faults.test(index_of(Fault::kActuatorMismatch)));
  sim.inputs.operator_input.acknowledge = true;
  sim.step();
  EXPECT_TRUE(sim.output.latched_faults.test(index_of(Fault::kActuatorMismatch)));
  bool refused = false;
  for (const auto& e : sim.events) refused = refused || e.kind == SupervisorEventKind::kRequestRefused;
  EXPECT_TRUE(refused);
}

// A policy that stops at once for a bus-off and degrades for a GPS jump.
SupervisorConfig strict_bus_off() {
  SupervisorConfig config;
  FaultPolicy& bus_off = config.faults[static_cast<std::size_t>(index_of(Fault::kCanBusOff))];
  bus_off.action = FaultAction::kSafeStop;
  bus_off.ride_through_s = kNoLimit;
  config.faults[static_cast<std::size_t>(index_of(Fault::kGpsJump))].action = FaultAction::kDecentralized;
  return config;
}

TEST(SupervisorRecoveryTest, SimultaneousFaultsResolveToTheMostSevere) {
  SimVehicle sim(strict_bus_off());
  sim.engage();
  sim.run(2.0);
  // In one tick: a GPS jump (DECENTRALIZED) and bus-off (SAFE_STOP), as a policy may say.
  sim.fault = [](SupervisorInputs& in, double) {
    in.gps[0].jump_rejected = true;
    in.can.bus_off = true;
  };
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kSafeStop);
  EXPECT_STREQ(sim.output.reason, "can_bus_off");
  EXPECT_TRUE(sim.output.active_faults.test(index_of(Fault::kGpsJump)));
  const SupervisorEvent* change = sim.first_mode_change(Mode::kSafeStop);
  ASSERT_NE(change, nullptr);
  EXPECT_EQ(change->from, Mode::kCooperative);
  EXPECT_EQ(change->fault, Fault::kCanBusOff);
  EXPECT_EQ(sim.first_mode_change(Mode::kDecentralized), nullptr) << "no detour through the milder mode";
}

TEST(SupervisorRecoveryTest, MilderFaultClearingDoesNotLowerASevererOnesMode) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(2.0);
  sim.gps_silent[0] = true;
  sim.run(0.5);
  ASSERT_EQ(sim.output.mode, Mode::kDecentralized);
  sim.fault = [](SupervisorInputs& in, double) { in.tracking_error_m[0] = 0.95; };
  sim.run(0.3);
  ASSERT_EQ(sim.output.mode, Mode::kSafeStop);
  sim.gps_silent[0] = false;
  sim.run(4.0);
  EXPECT_NE(sim.output.mode, Mode::kDecentralized);
}

TEST(SupervisorRecoveryTest, CanLossDoesNotLatchStuckSensorOrActuatorFaults) {
  SupervisorConfig config;
  config.can.messages.push_back(CanMessageConfig{"SensorReport", 0.3, FaultAction::kSafeStop});
  SimVehicle sim(config);
  sim.engage();
  sim.run(2.0);
  // All sensor frames lost for 3 s: the driver holds the last readings while the safe stop
  // moves the vehicle (speed ramps down, steering follows pure pursuit).
  const MeasuredSignals held = sim.inputs.measured;
  const double t0 = sim.t_s;
  sim.fault = [held, t0](SupervisorInputs& in, double t) {
    in.measured = held;
    in.can.messages[0].age_s = 0.01 + (t - t0);
    in.commands.trailer_steering_rad = 0.1;
  };
  sim.run(3.0);
  ASSERT_TRUE(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kCanMessageLost) != nullptr);
  sim.fault = nullptr;
  ASSERT_GE(sim.run(6.0, [](const SupervisorOutput& o) { return o.mode == Mode::kStopped; }), 0.0);
  sim.run(4.0);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck), nullptr);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorMismatch), nullptr);
  EXPECT_TRUE(sim.output.latched_faults.none());
  sim.inputs.operator_input.resume = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kCooperative) << "no acknowledgement needed after a CAN loss";
}

TEST(SupervisorRecoveryTest, TrackingWarningBandIsReportedWithoutModeChange) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) { in.tracking_error_m[1] = 0.6; };
  sim.run(1.0);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  const SupervisorEvent* warning = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kTrackingWarning);
  ASSERT_NE(warning, nullptr);
  EXPECT_DOUBLE_EQ(warning->value, 0.6);
  EXPECT_DOUBLE_EQ(warning->threshold, 0.5);
  EXPECT_STREQ(warning->subject, "trailer");
}

TEST(SupervisorRecoveryTest, EngageIsRefusedWhileASafeStopFaultIsHeld) {
  SimVehicle sim(SupervisorConfig{});
  sim.fault = [](SupervisorInputs& in, double) { in.can.bus_off = true; };
  sim.run(0.5);
  sim.engage();
  EXPECT_EQ(sim.output.mode, Mode::kIdle);
  bool refused = false;
  for (const auto& e : sim.events) refused = refused || (e.kind == SupervisorEventKind::kRequestRefused && e.reason == std::string("engage_refused"));
  EXPECT_TRUE(refused);
}

TEST(SupervisorRecoveryTest, EngagingSelectsTheConfiguredNominalMode) {
  SupervisorConfig config;
  config.nominal_mode = Mode::kCentralized;
  SimVehicle sim(config);
  sim.run(0.5);
  EXPECT_EQ(sim.output.mode, Mode::kIdle);
  sim.engage();
  EXPECT_EQ(sim.output.mode, Mode::kCentralized);
  EXPECT_EQ(sim.output.controllers, ControllerSet::kCentralized);
  EXPECT_STREQ(sim.output.reason, "engaged");
}

TEST(SupervisorRecoveryTest, DecentralizedAsTheNominalModeRunsAtTheNominalSpeedLimit) {
  SupervisorConfig config;
  config.nominal_mode = Mode::kDecentralized;
  SimVehicle sim(config);
  sim.engage();
  sim.run(1.0);
  ASSERT_EQ(sim.output.mode, Mode::kDecentralized);
  EXPECT_DOUBLE_EQ(sim.output.speed_limit_mps, config.nominal_speed_limit_mps);
  // As a fallback the reduced limit applies: ReturnsToNominalOnlyAfterTheCauseClearedForHoldTime.
}

TEST(SupervisorRecoveryTest, SafeStopReportsRequestStandstillAndDistanceWithinTheSpecsTime) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  sim.inputs.operator_input.stop = true;
  sim.step();
  ASSERT_EQ(sim.output.mode, Mode::kSafeStop);
  EXPECT_FALSE(sim.output.safe_stop.emergency);
  EXPECT_STREQ(sim.output.reason, "operator_stop");
  const double requested_s = sim.output.stop_requested_at_s;
  EXPECT_DOUBLE_EQ(requested_s, sim.t_s);
  const double v0 = sim.output.stop_request_speed_mps;
  EXPECT_NEAR(v0, 1.0, 0.1);
  const double stopped_s = sim.run(10.0, [](const SupervisorOutput& o) { return o.mode == Mode::kStopped; });
  ASSERT_GE(stopped_s, 0.0);
  EXPECT_DOUBLE_EQ(sim.output.standstill_at_s, stopped_s);
  // hil-interface.md: standstill within speed / 0.5 m/s^2 + 2 s.
  EXPECT_LE(stopped_s - requested_s, v0 / 0.5 + 2.0);
  EXPECT_GE(stopped_s - requested_s, v0 / 0.5) << "the ramp must be the configured 0.5 m/s^2, not steeper";
  // A ramp at 0.5 m/s^2 from 1 m/s covers 1 m; the plant lags the setpoint by 0.3 s (0.3 m).
  EXPECT_NEAR(sim.output.stop_distance_m, v0 * v0 / (2 * 0.5) + 0.3 * v0, 0.15);
  EXPECT_STREQ(sim.output.reason, "standstill");
  EXPECT_TRUE(sim.output.speed_valve_closed);
}

TEST(SupervisorRecoveryTest, PathCompleteStopsOnThePath) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(2.0);
  sim.inputs.operator_input.path_complete = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kSafeStop);
  EXPECT_STREQ(sim.output.reason, "path_complete");
  sim.fault = [](SupervisorInputs& in, double) { in.operator_input.path_complete = true; };
  ASSERT_GE(sim.run(6.0, [](const SupervisorOutput& o) { return o.mode == Mode::kStopped; }), 0.0);
  EXPECT_STREQ(sim.output.reason, "path_complete") << "hil-interface.md: STOPPED, reason path_complete";
  sim.inputs.operator_input.resume = true;
  sim.step();
  EXPECT_EQ(sim.output.mode, Mode::kStopped) << "the path's end still holds the stop";
}

TEST(SupervisorRecoveryTest, InvalidEstimateMakesTheSafeStopAnEmergencyStop) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(2.0);
  sim.fault = [](SupervisorInputs& in, double) { in.estimator.status = EstimatorStatus::kSolverFailed; };
  ASSERT_GE(sim.run(1.0, [](const SupervisorOutput& o) { return o.mode == Mode::kSafeStop; }), 0.0);
  EXPECT_TRUE(sim.output.safe_stop.emergency);  // the safe-stop controller then steers straight
  const double requested_s = sim.output.stop_requested_at_s;
  const double stopped_s = sim.run(5.0, [](const SupervisorOutput& o) { return o.mode == Mode::kStopped; });
  ASSERT_GE(stopped_s, 0.0);
  EXPECT_LE(stopped_s - requested_s, 1.0 / 1.5 + 1.0);
}

TEST(SupervisorRecoveryTest, NonFiniteCommandIsReplacedByTheLastFiniteOne) {
  SupervisorConfig config;
  config.faults[static_cast<std::size_t>(index_of(Fault::kNonFiniteInput))].action = FaultAction::kReport;
  config.faults[static_cast<std::size_t>(index_of(Fault::kCommandOutOfBounds))].action = FaultAction::kReport;
  SimVehicle sim(config);
  sim.engage();
  sim.tractor_steer_cmd_rad = 0.05;
  sim.run(1.0);
  const double last_rad = sim.output.tractor_steering_cmd_rad;
  ASSERT_NE(last_rad, 0.0);
  sim.fault = [](SupervisorInputs& in, double) { in.commands.tractor_steering_rad = NAN; };
  sim.step();
  EXPECT_TRUE(sim.output.commands_clamped);
  EXPECT_DOUBLE_EQ(sim.output.tractor_steering_cmd_rad, last_rad);
  EXPECT_TRUE(sim.output.active_faults.test(index_of(Fault::kNonFiniteInput)));
  EXPECT_TRUE(sim.output.active_faults.test(index_of(Fault::kCommandOutOfBounds)));
}

TEST(SupervisorRecoveryTest, CommandBeyondBoundIsClamped) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) { in.commands.trailer_steering_rad = -0.9; };
  sim.step();
  EXPECT_TRUE(sim.output.commands_clamped);
  EXPECT_DOUBLE_EQ(sim.output.trailer_steering_cmd_rad, -0.4363323129985824 + 1e-4);
}

// The bus encodes SteerAngleCmd in steps of 1e-4 rad (hitch.dbc): a command clamped to the
// bound must still be within it once rounded to that step.
TEST(SupervisorRecoveryTest, ClampedCommandsStayWithinTheBoundsOnceEncodedOnTheBus) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(1.0);
  sim.fault = [](SupervisorInputs& in, double) {
    in.commands.tractor_steering_rad = 0.7;
    in.commands.trailer_steering_rad = -0.5;
  };
  sim.step();
  const auto on_bus = [](double rad) { return std::round(rad / 1e-4) * 1e-4; };
  EXPECT_LE(std::abs(on_bus(sim.output.tractor_steering_cmd_rad)), 0.6108652381980153);
  EXPECT_LE(std::abs(on_bus(sim.output.trailer_steering_cmd_rad)), 0.4363323129985824);
  EXPECT_GT(std::abs(sim.output.tractor_steering_cmd_rad), 0.6108652381980153 - 2e-4);
}

TEST(SupervisorRecoveryTest, TimeGoingBackwardsIsCountedAndIgnored) {
  std::string error;
  auto supervisor = Supervisor::create(strict_bus_off(), error);
  ASSERT_TRUE(supervisor) << error;
  SupervisorInputs in;
  in.operator_input.engage = true;
  EXPECT_EQ(supervisor->step(in, 1.0).mode, Mode::kCooperative);
  in.operator_input = OperatorInput{};
  in.can.present = true;
  in.can.bus_off = true;
  EXPECT_EQ(supervisor->step(in, 0.5).mode, Mode::kCooperative);
  EXPECT_EQ(supervisor->step(in, NAN).mode, Mode::kCooperative);
  EXPECT_EQ(supervisor->bad_time_count(), 2u);
  // A standing vehicle: the safe stop is at standstill at once.
  EXPECT_EQ(supervisor->step(in, 1.01).mode, Mode::kStopped);
  SupervisorEvent e;
  std::vector<Mode> modes;
  while (supervisor->pop_event(e)) {
    if (e.kind == SupervisorEventKind::kModeChange) modes.push_back(e.to);
  }
  EXPECT_EQ(modes, (std::vector<Mode>{Mode::kCooperative, Mode::kSafeStop, Mode::kStopped}));
}

TEST(SupervisorRecoveryTest, InvalidConfigurationIsRefusedWithAReason) {
  SupervisorConfig config;
  config.gps.lost_s = 0.1;
  std::string error;
  EXPECT_EQ(Supervisor::create(config, error), nullptr);
  EXPECT_EQ(error, "gps.lost_s must be > gps.dropout_s");
  config = SupervisorConfig{};
  config.safe_stop.decel_mps2 = 0.3;
  EXPECT_EQ(Supervisor::create(config, error), nullptr);
  EXPECT_NE(error.find("decel_mps2"), std::string::npos);
}

}  // namespace
}  // namespace hitch::supervisor::test
