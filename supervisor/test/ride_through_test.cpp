// The fail-operational policy (fault_policy.hpp, the defaults of supervisor_config.cpp),
// table-driven in simulated time: each fault at the edge of the availability contract's
// ride-through range degrades the mode, never stops, and the supervisor returns to the nominal
// mode by itself once the fault has been clear for its hold time; just past the range it stops.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

struct RideThroughCase {
  std::string name;
  double duration_s;  // how long the fault is injected
  std::function<void(SupervisorInputs&)> fault;
  Mode degraded;         // the mode it must reach (kIdle: any mode short of a stop)
  Fault expected_fault;  // raised within 0.5 s of the injection
  bool stops;            // past the range: a safe stop, not a recovery
  double recover_within_s;  // after the fault ends: back to the nominal mode within this
  bool estimator_rate = false;  // the estimator's samples come at its 20 Hz (the fault sets overrun)
  double detect_within_s = 0.5;  // the fault's detection budget (hil-interface.md)
};

const SupervisorEvent* last_mode_change(const SimVehicle& sim, Mode to) {
  for (auto e = sim.events.rbegin(); e != sim.events.rend(); ++e) {
    if (e->kind == SupervisorEventKind::kModeChange && e->to == to) return &*e;
  }
  return nullptr;
}

std::vector<RideThroughCase> ride_through_cases() {
  const auto nan_speed = [](SupervisorInputs& in) { in.measured.speed_mps = NAN; };
  const auto nan_hitch = [](SupervisorInputs& in) { in.measured.hitch_angle_rad = NAN; };
  const auto bus_off = [](SupervisorInputs& in) { in.can.bus_off = true; };
  // The driver restarting within its budget (a 0.15 s bus-off is about 7 restarts at
  // restart-ms 20), and the driver having spent it.
  const auto bus_off_retrying = [](SupervisorInputs& in) {
    in.can.bus_off = true;
    in.can.bus_off_recovering = true;
    in.can.bus_off_restarts = 7;
  };
  const auto restart_budget_spent = [](SupervisorInputs& in) {
    in.can.bus_off = true;
    in.can.bus_off_gave_up = true;
    in.can.bus_off_restarts = 16;
  };
  const auto tractor_overrun = [](SupervisorInputs& in) { in.solvers[0].overrun = true; };
  const auto estimator_overrun = [](SupervisorInputs&) {};
  return {
      // nan: one signal for up to 1 s rides through; 1.2 s stops.
      {"NanSpeedFor1sRidesThrough", 1.0, nan_speed, Mode::kDecentralized, Fault::kNonFiniteInput, false, 1.0 + 0.1},
      {"NanHitchAngleFor1sRidesThrough", 1.0, nan_hitch, Mode::kDecentralized, Fault::kNonFiniteInput, false, 1.1},
      {"NanSpeedFor1_2sStops", 1.2, nan_speed, Mode::kDecentralized, Fault::kNonFiniteInput, true, 0.0},
      // can_bus_off: up to 0.15 s rides through; 0.25 s (the actuators hold after 0.2 s) stops.
      {"BusOffFor0_15sRidesThrough", 0.15, bus_off, Mode::kDecentralized, Fault::kCanBusOff, false, 1.1},
      {"BusOffFor0_25sStops", 0.25, bus_off, Mode::kDecentralized, Fault::kCanBusOff, true, 0.0},
      {"BusOffRecoveringWithinItsBudgetFor0_15sRidesThrough", 0.15, bus_off_retrying, Mode::kDecentralized,
       Fault::kCanBusOff, false, 1.1},
      // Spent: no outage to wait out, a stop at once however short.
      {"BusOffRestartBudgetSpentStops", 0.05, restart_budget_spent, Mode::kSafeStop, Fault::kCanBusOff, true, 0.0},
      // solver_overrun: the controllers ride through any duration (their previous plan, shifted).
      {"TractorOverrunFor10sRidesThrough", 10.0, tractor_overrun, Mode::kDecentralized, Fault::kSolverOverrun, false,
       // the window of 10 samples drains, then the fault's 1 s hold
       10 * SimVehicle::kControlPeriod + 1.0 + 0.1, false, 3 * SimVehicle::kControlPeriod},
      // estimator: up to 3 s rides through, 3.6 s stops (its overrun is raised after 3 samples).
      {"EstimatorOverrunFor3sRidesThrough", 3.0, estimator_overrun, Mode::kDecentralized, Fault::kSolverOverrun, false,
       8 * 0.05 + 1.0 + 0.1, true},
      {"EstimatorOverrunFor3_6sStops", 3.6, estimator_overrun, Mode::kDecentralized, Fault::kSolverOverrun, true, 0.0,
       true},
  };
}

class RideThroughTest : public ::testing::TestWithParam<RideThroughCase> {};

TEST_P(RideThroughTest, DegradesThenRecoversWithoutAnOperatorOrStopsPastTheRange) {
  const RideThroughCase& c = GetParam();
  SupervisorConfig config;
  SimVehicle sim(config);
  sim.inputs.solvers[0].present = true;
  sim.inputs.solvers[static_cast<std::size_t>(SolverSlot::kEstimator)].present = true;
  sim.engage();
  sim.run(5.0);
  ASSERT_EQ(sim.output.mode, config.nominal_mode);
  ASSERT_TRUE(sim.output.held_faults.none()) << sim.output.held_faults;

  const double t0_s = sim.t_s;
  long tick = 0;
  sim.fault = [&c, t0_s, &tick](SupervisorInputs& in, double t) {
    const bool active = t < t0_s + c.duration_s - 1e-9;
    if (active) c.fault(in);
    if (c.estimator_rate && tick++ % 5 == 0) {
      SolverInput& estimator = in.solvers[static_cast<std::size_t>(SolverSlot::kEstimator)];
      ++estimator.heartbeat;
      estimator.overrun = active;
    }
  };
  bool degraded = false;
  bool stopped = false;
  sim.run(c.duration_s, [&](const SupervisorOutput& o) {
    degraded = degraded || o.mode == c.degraded;
    stopped = stopped || o.mode == Mode::kSafeStop || o.mode == Mode::kStopped;
    return false;
  });
  const SupervisorEvent* raised = sim.first_event(SupervisorEventKind::kFaultRaised, c.expected_fault);
  ASSERT_NE(raised, nullptr) << to_string(c.expected_fault) << " was not raised";
  EXPECT_LE(raised->t_s - t0_s, c.detect_within_s + 1e-9) << "detection is not the response: it stays within its budget";
  EXPECT_TRUE(degraded) << "never reached " << to_string(c.degraded);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kSensorStuck), nullptr)
      << "a NaN burst or a CAN hold is no evidence of a stuck sensor";

  if (c.stops) {
    // A fault whose monitor drains a window (the solver's) stays active a little longer.
    sim.run(1.0, [&](const SupervisorOutput& o) {
      stopped = stopped || o.mode == Mode::kSafeStop;
      return stopped;
    });
    EXPECT_TRUE(stopped) << "past its ride-through range the fault must stop; mode " << to_string(sim.output.mode);
    return;
  }
  EXPECT_FALSE(stopped) << "stopped within the ride-through range";
  const double back_s = sim.run(c.recover_within_s + 1.0, [&](const SupervisorOutput& o) {
    return o.mode == config.nominal_mode;
  });
  ASSERT_GE(back_s, 0.0) << "did not return to " << to_string(config.nominal_mode) << " by itself; mode "
                         << to_string(sim.output.mode) << ", held " << sim.output.held_faults;
  EXPECT_LE(back_s - (t0_s + c.duration_s), c.recover_within_s + 1e-9);
  const SupervisorEvent* back = last_mode_change(sim, config.nominal_mode);
  ASSERT_NE(back, nullptr);
  EXPECT_STREQ(back->reason, "recovered");
  EXPECT_TRUE(sim.output.latched_faults.none()) << "a ride-through fault latched: " << sim.output.latched_faults;
  RecordProperty("recovered_after_s", std::to_string(back_s - (t0_s + c.duration_s)));
}

INSTANTIATE_TEST_SUITE_P(Table, RideThroughTest, ::testing::ValuesIn(ride_through_cases()),
                         [](const ::testing::TestParamInfo<RideThroughCase>& param_info) { return param_info.param.name; });

// A fault's speed cap holds while it is held and lifts with its release.
TEST(FaultPolicyTest, AHeldFaultsSpeedCapLowersTheLimitUntilItIsReleased) {
  SupervisorConfig config;
  FaultPolicy& dropout = config.faults[static_cast<std::size_t>(index_of(Fault::kGpsDropout))];
  dropout.action = FaultAction::kReport;
  dropout.speed_limit_mps = 0.6;
  dropout.hold_s = 0.5;
  SimVehicle sim(config);
  sim.engage();
  sim.run(3.0);
  ASSERT_DOUBLE_EQ(sim.output.speed_limit_mps, config.nominal_speed_limit_mps);
  sim.gps_silent[0] = true;
  sim.run(1.0);
  EXPECT_EQ(sim.output.mode, config.nominal_mode) << "report: no mode change";
  EXPECT_DOUBLE_EQ(sim.output.speed_limit_mps, 0.6);
  sim.gps_silent[0] = false;
  sim.run(0.3);
  EXPECT_DOUBLE_EQ(sim.output.speed_limit_mps, 0.6) << "still held within its 0.5 s";
  sim.run(0.4);
  EXPECT_DOUBLE_EQ(sim.output.speed_limit_mps, config.nominal_speed_limit_mps);
}

// A stuck hitch-angle sensor rides through on the estimate; a stuck steering sensor stops and latches.
TEST(FaultPolicyTest, SubjectsHaveResponsesOfTheirOwn) {
  const SupervisorConfig config;
  const FaultPolicy& stuck = config.faults[static_cast<std::size_t>(index_of(Fault::kSensorStuck))];
  EXPECT_EQ(stuck.for_subject("hitch_angle").action, FaultAction::kDecentralized);
  EXPECT_FALSE(stuck.for_subject("hitch_angle").latching);
  EXPECT_EQ(stuck.for_subject("speed").action, FaultAction::kDecentralized);
  EXPECT_EQ(stuck.for_subject("tractor_steering").action, FaultAction::kSafeStop);
  EXPECT_TRUE(stuck.for_subject("trailer_steering").latching);
}

// A fault's own hold time releases it sooner than the top-level hold_s.
TEST(FaultPolicyTest, AFaultsOwnHoldTimeDecidesItsRelease) {
  SupervisorConfig config;
  config.hold_s = 3.0;
  FaultPolicy& dropout = config.faults[static_cast<std::size_t>(index_of(Fault::kGpsDropout))];
  dropout.action = FaultAction::kDecentralized;
  dropout.hold_s = 0.5;
  SimVehicle sim(config);
  sim.engage();
  sim.run(3.0);
  sim.gps_silent[1] = true;
  sim.run(1.0);
  ASSERT_EQ(sim.output.mode, Mode::kDecentralized);
  sim.gps_silent[1] = false;
  const double cleared_s = sim.t_s;
  const double back_s = sim.run(3.0, [&](const SupervisorOutput& o) { return o.mode == config.nominal_mode; });
  ASSERT_GE(back_s, 0.0);
  EXPECT_LT(back_s - cleared_s, 0.5 + 0.1);
  EXPECT_GE(back_s - cleared_s, 0.5 - 0.05);
}

}  // namespace
}  // namespace hitch::supervisor::test
