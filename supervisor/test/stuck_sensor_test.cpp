// Stuck sensors: detected within 3 s of the true signal moving 2 degrees (0.1 m/s for speed)
// away from the stuck value (hil-interface.md), whether the stuck reading is frozen or noisy.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

// Runs until the fault is raised; returns (time the truth moved away, time raised).
struct StuckRun {
  double moved_s = -1.0;
  double raised_s = -1.0;
};

StuckRun run_until_stuck(SimVehicle& sim, const std::function<double(const Plant&)>& truth, double stuck_value,
                         double moved_by, double duration_s) {
  StuckRun run;
  const double end_s = sim.t_s + duration_s;
  while (sim.t_s < end_s && run.raised_s < 0.0) {
    sim.step();
    if (run.moved_s < 0.0 && std::abs(truth(sim.plant) - stuck_value) > moved_by) run.moved_s = sim.t_s;
    const SupervisorEvent* e = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck);
    if (e != nullptr) run.raised_s = e->t_s;
  }
  return run;
}

TEST(StuckSensorTest, FrozenHitchAngleIsDetectedWithin3sOfTheTruthMoving2Degrees) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.inputs.measured.hitch_angle_rad;
  sim.fault = [stuck](SupervisorInputs& in, double) {
    in.measured.hitch_angle_rad = stuck;
    in.commands.trailer_steering_rad = 0.2;  // the trailer swings out: beta moves
  };
  const StuckRun run = run_until_stuck(sim, [](const Plant& p) { return p.beta_rad(); }, stuck, 2 * kDeg, 10.0);
  ASSERT_GE(run.moved_s, 0.0);
  ASSERT_GE(run.raised_s, 0.0);
  EXPECT_LE(run.raised_s - run.moved_s, 3.0);
  RecordProperty("latency_after_moving_away_s", std::to_string(run.raised_s - run.moved_s));
  EXPECT_STREQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck)->subject, "hitch_angle");
}

// A hitch reading quantised to 1 degree that freezes while the angle is near the edge of its
// step, an estimated trailer heading biased by 1.5 degrees against the way the angle then goes,
// and an angle that leaves the frozen value by little more than the 2 degrees that matter, for
// about 1.5 s. The tests against the estimate cannot see it (the bias eats the departure); the
// model's prediction from where the reading froze can.
StuckRun run_short_departure_with_biased_estimate(const SupervisorConfig& config) {
  SimVehicle sim(config);
  sim.angle_noise = false;
  sim.engage();
  sim.run(3.0);
  const double t0 = sim.t_s;
  sim.fault = [](SupervisorInputs& in, double) { in.commands.trailer_steering_rad = 0.055; };  // beta swings negative
  sim.run(2.0, [&](const SupervisorOutput&) { return sim.plant.beta_rad() < -0.45 * kDeg; });
  const double stuck = sim.inputs.measured.hitch_angle_rad;  // 0: the angle is half a step away
  auto heartbeat = std::make_shared<std::uint64_t>(0);
  sim.fault = [stuck, t0, heartbeat](SupervisorInputs& in, double t) {
    in.measured.hitch_angle_rad = stuck;
    if (in.estimator.heartbeat != *heartbeat) {
      *heartbeat = in.estimator.heartbeat;
      in.estimator.trailer_yaw_rad -= 1.5 * kDeg;  // implied beta 1.5 deg high
    }
    in.commands.trailer_steering_rad = t - t0 < 2.5 ? 0.055 : 0.0;
  };
  return run_until_stuck(sim, [](const Plant& p) { return p.beta_rad(); }, stuck, 2 * kDeg, 8.0);
}

TEST(StuckSensorTest, FrozenHitchAngleLeavingBy2DegreesBrieflyIsFoundDespiteABiasedEstimate) {
  const StuckRun run = run_short_departure_with_biased_estimate(SupervisorConfig{});
  ASSERT_GE(run.moved_s, 0.0);
  ASSERT_GE(run.raised_s, 0.0);
  EXPECT_LE(run.raised_s - run.moved_s, 3.0);
  RecordProperty("latency_after_moving_away_s", std::to_string(run.raised_s - run.moved_s));

  SupervisorConfig estimate_only;  // the same run judged by the tests against the estimate alone
  estimate_only.stuck_sensor.frozen_model_angle_rad = 1.0;
  const StuckRun blind = run_short_departure_with_biased_estimate(estimate_only);
  ASSERT_GE(blind.moved_s, 0.0);
  EXPECT_TRUE(blind.raised_s < 0.0 || blind.raised_s - blind.moved_s > 3.0);
}

TEST(StuckSensorTest, NoisyStuckHitchAngleIsDetectedByItsResidual) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.plant.beta_rad();
  auto noise = std::make_shared<std::mt19937>(7);
  sim.fault = [stuck, noise](SupervisorInputs& in, double) {
    std::normal_distribution<double> n(0.0, 0.0175);
    in.measured.hitch_angle_rad = std::round((stuck + n(*noise)) / kDeg) * kDeg;
    in.commands.trailer_steering_rad = 0.2;
  };
  const StuckRun run = run_until_stuck(sim, [](const Plant& p) { return p.beta_rad(); }, stuck, 2 * kDeg, 10.0);
  ASSERT_GE(run.moved_s, 0.0);
  ASSERT_GE(run.raised_s, 0.0);
  EXPECT_LE(run.raised_s - run.moved_s, 3.0);
  RecordProperty("latency_after_moving_away_s", std::to_string(run.raised_s - run.moved_s));
}

TEST(StuckSensorTest, FrozenSpeedIsDetectedWithin3sOfTheTruthMoving0_1mps) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.inputs.measured.speed_mps;
  sim.fault = [stuck](SupervisorInputs& in, double) { in.measured.speed_mps = stuck; };
  sim.speed_setpoint_mps = 0.3;
  const StuckRun run = run_until_stuck(sim, [](const Plant& p) { return p.speed_mps; }, stuck, 0.1, 10.0);
  ASSERT_GE(run.moved_s, 0.0);
  ASSERT_GE(run.raised_s, 0.0);
  EXPECT_LE(run.raised_s - run.moved_s, 3.0);
  RecordProperty("latency_after_moving_away_s", std::to_string(run.raised_s - run.moved_s));
  EXPECT_STREQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck)->subject, "speed");
}

// A speed reading frozen at cruise while the vehicle slows: once it is found stuck the
// vehicle runs on the estimated speed, and so do the limits. Judged on the frozen 1 m/s, the
// degraded mode's 0.5 m/s limit read as an overspeed and stopped a ride-through fault.
TEST(StuckSensorTest, AFrozenSpeedRiddenThroughIsJudgedAgainstTheLimitsOnTheEstimatedSpeed) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.inputs.measured.speed_mps;
  ASSERT_GT(stuck, 0.9);
  sim.fault = [stuck](SupervisorInputs& in, double) { in.measured.speed_mps = stuck; };
  sim.speed_setpoint_mps = 0.3;
  bool from_estimate = false;
  sim.run(10.0, [&](const SupervisorOutput& out) {
    from_estimate = from_estimate || out.speed_from_estimate;
    return false;
  });
  const SupervisorEvent* stuck_event = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck);
  ASSERT_NE(stuck_event, nullptr);
  EXPECT_STREQ(stuck_event->subject, "speed");
  EXPECT_TRUE(from_estimate);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kOverspeed), nullptr);
  EXPECT_TRUE(is_tracking(sim.output.mode)) << to_string(sim.output.mode);
  EXPECT_LT(sim.plant.speed_mps, 0.5);
}

TEST(StuckSensorTest, NoisyStuckSpeedIsDetectedAgainstTheEstimatesGroundSpeed) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  auto noise = std::make_shared<std::mt19937>(9);
  sim.fault = [noise](SupervisorInputs& in, double) {
    std::normal_distribution<double> n(0.0, 0.1);
    in.measured.speed_mps = 1.0 + n(*noise);
  };
  sim.speed_setpoint_mps = 0.0;
  const StuckRun run = run_until_stuck(sim, [](const Plant& p) { return p.speed_mps; }, 1.0, 0.1, 10.0);
  ASSERT_GE(run.moved_s, 0.0);
  ASSERT_GE(run.raised_s, 0.0);
  EXPECT_LE(run.raised_s - run.moved_s, 3.0);
  RecordProperty("latency_after_moving_away_s", std::to_string(run.raised_s - run.moved_s));
}

// Campaign run 86 (session 3): the speed sensor froze at cruise, a bus-off then held every
// reading while the safe stop braked to standstill; when the bus came back the frozen reading
// was still there, far from the zero setpoint.
TEST(StuckSensorTest, FrozenSpeedThroughACanHoldIsCaughtWhenTheDataFlowsAgain) {
  SupervisorConfig config;
  config.can.messages.push_back(CanMessageConfig{"WheelEncoders", 0.3, FaultAction::kSafeStop});
  SimVehicle sim(config);
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.inputs.measured.speed_mps;
  sim.fault = [stuck](SupervisorInputs& in, double) { in.measured.speed_mps = stuck; };
  sim.run(2.0);  // frozen at a steady speed: nothing to see yet
  ASSERT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck), nullptr);
  const double t0 = sim.t_s;
  sim.fault = [stuck, t0](SupervisorInputs& in, double t) {
    in.measured.speed_mps = stuck;
    in.can.bus_off = t - t0 < 2.5;  // the stop it causes brakes to standstill meanwhile
  };
  sim.run(5.0, [](const SupervisorOutput&) { return false; });
  const SupervisorEvent* stuck_event = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck);
  ASSERT_NE(stuck_event, nullptr);
  EXPECT_GT(stuck_event->t_s, t0 + 2.5);
  EXPECT_LE(stuck_event->t_s, t0 + 2.5 + 1.0);
  EXPECT_STREQ(stuck_event->subject, "speed");
}

TEST(StuckSensorTest, ALiveSpeedSensorThroughACanHoldRaisesNothing) {
  SupervisorConfig config;
  config.can.messages.push_back(CanMessageConfig{"WheelEncoders", 0.3, FaultAction::kSafeStop});
  SimVehicle sim(config);
  sim.engage();
  sim.run(3.0);
  const double held = sim.inputs.measured.speed_mps;
  const double t0 = sim.t_s;
  sim.fault = [held, t0](SupervisorInputs& in, double t) {
    const bool off = t - t0 < 1.5;
    in.can.bus_off = off;
    if (off) in.measured.speed_mps = held;  // the driver holds its last reading
  };
  sim.run(6.0);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck), nullptr);
}

TEST(StuckSensorTest, AStuckSensorWhoseSignalDoesNotMoveRaisesNothing) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.inputs.measured.hitch_angle_rad;
  sim.fault = [stuck](SupervisorInputs& in, double) { in.measured.hitch_angle_rad = stuck; };
  sim.run(10.0);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck), nullptr);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
}

// The drawbar sensor (HitchGeometry::kDrawbar, the supervisor's default): on a steady arc with
// the trailer steered, the reading is beta at RJ1 = theta - psi + delta_i, constant at the
// 1-degree resolution, while theta - psi is delta_i away (the 0.8 m/s HIL false alarm).
SimVehicle drawbar_sim() {
  SimVehicle sim(SupervisorConfig{}, 0.8, 1, HitchGeometry::kDrawbar);
  sim.speed_setpoint_mps = 0.8;
  return sim;
}

void steer_an_arc(SimVehicle& sim, double tractor_rad, double trailer_rad) {
  const auto previous = sim.fault;
  sim.fault = [=](SupervisorInputs& in, double t_s) {
    if (previous) previous(in, t_s);
    in.commands.tractor_steering_rad = tractor_rad;
    in.commands.trailer_steering_rad = trailer_rad;
    in.tracking_error_m = {0.05, 0.05};  // on its (curved) path
  };
}

TEST(StuckSensorTest, ASteadyArcWithTheTrailerSteeredRaisesNothingAtTheDrawbar) {
  SimVehicle sim = drawbar_sim();
  sim.angle_noise = false;  // the reading is exactly constant once the arc is steady
  sim.engage();
  steer_an_arc(sim, 8.0 * kDeg, -6.0 * kDeg);
  sim.run(10.0);
  const double settled = sim.inputs.measured.hitch_angle_rad;
  sim.run(30.0);
  EXPECT_EQ(sim.inputs.measured.hitch_angle_rad, settled);  // constant for the last 30 s
  EXPECT_GT(std::abs(sim.plant.delta_i_rad), 5.0 * kDeg);
  const SupervisorEvent* e = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck);
  EXPECT_EQ(e, nullptr) << e->subject << " " << e->value << " " << e->threshold << " at " << e->t_s;
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
}

TEST(StuckSensorTest, AFrozenDrawbarSensorIsCaughtDuringASteeringChange) {
  SimVehicle sim = drawbar_sim();
  sim.engage();
  sim.run(3.0);
  const double stuck = sim.inputs.measured.hitch_angle_rad;
  sim.fault = [stuck](SupervisorInputs& in, double) { in.measured.hitch_angle_rad = stuck; };
  steer_an_arc(sim, 10.0 * kDeg, -5.0 * kDeg);
  const StuckRun run = run_until_stuck(
      sim, [](const Plant& p) { return p.beta_rad() + p.delta_i_rad; }, stuck, 2 * kDeg, 10.0);
  ASSERT_GE(run.moved_s, 0.0);
  ASSERT_GE(run.raised_s, 0.0);
  EXPECT_LE(run.raised_s - run.moved_s, 3.0);
  RecordProperty("latency_after_moving_away_s", std::to_string(run.raised_s - run.moved_s));
  EXPECT_STREQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck)->subject, "hitch_angle");
}

TEST(StuckSensorTest, SpeedResidualIsOffWhileDeadReckoning) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(3.0);
  // Dead reckoning integrates the encoder: the estimate's ground speed is no independent check.
  // (The same reading without dead reckoning is a residual of 1 m/s: see the test above.)
  sim.fault = [](SupervisorInputs& in, double) {
    in.estimator.dead_reckoning = true;
    in.measured.speed_mps = 0.0;
  };
  sim.run(3.0);
  const SupervisorEvent* e = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck);
  EXPECT_EQ(e, nullptr) << e->subject << " " << e->value << " " << e->threshold << " at " << e->t_s;
}

}  // namespace
}  // namespace hitch::supervisor::test
