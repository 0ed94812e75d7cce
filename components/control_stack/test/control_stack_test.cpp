#include "components/control_stack/control_stack.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "contracts/path/paper_path.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::control_stack {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr auto kAllSets = {ControllerSetKind::kCooperative, ControllerSetKind::kCentralized,
                           ControllerSetKind::kDecentralized};

// The vehicle on the paper path's first line, 0.3 m to the right of it, at 1 m/s.
GpsPositions right_of_path() { return {5.0, -0.3, 2.6, -0.3}; }
GpsPositions right_of_path_after(int ticks) { return {5.0 + 0.05 * ticks, -0.3, 2.6 + 0.05 * ticks, -0.3}; }
SensorSample straight_ahead() { return {0.0, 0.0, 0.0, 1.0}; }

std::unique_ptr<ControlStack> make(const reference::Path& path, ControllerSetKind kind) {
  ControlStackConfig config;
  config.controller = kind;
  std::string error;
  auto stack = ControlStack::create(path, config, error);
  EXPECT_NE(stack, nullptr) << error;
  return stack;
}

// One GPS period of straight driving: five low-level samples, then the fix.
void drive_period(ControlStack& stack, int period) {
  for (int i = 0; i < 5; ++i) stack.sense_step(straight_ahead());
  stack.gps_step(right_of_path_after(period), 0.05);
}

TEST(ControlStackTest, EveryControllerSetSteersTowardsThePath) {
  const auto path = reference::paper_path();
  for (auto kind : kAllSets) {
    auto stack = make(path, kind);
    ASSERT_EQ(stack->start(right_of_path(), straight_ahead()), nmhe::NmheStatus::kOk);
    const auto sample = stack->control_step(nullptr);
    // Right of an eastbound line: steer left (positive) to get back.
    EXPECT_GT(sample.steering.tractor_rad, 0.0) << static_cast<int>(kind);
    EXPECT_TRUE(std::isfinite(sample.steering.trailer_rad));
    EXPECT_EQ(sample.steering.status, ocp::SolveStatus::kSuccess) << ocp::to_string(sample.steering.status);
    EXPECT_EQ(sample.source, SteeringSource::kSolve);
    EXPECT_EQ(sample.controller, kind);
  }
}

TEST(ControlStackTest, PlannedSteeringIsTheWholeHorizonStartingWithTheAppliedInput) {
  const auto path = reference::paper_path();
  for (auto kind : kAllSets) {
    auto stack = make(path, kind);
    ASSERT_EQ(stack->start(right_of_path(), straight_ahead()), nmhe::NmheStatus::kOk);
    const auto sample = stack->control_step(nullptr);
    const auto& set = stack->controllers();
    double tractor[64];
    double trailer[64];
    ASSERT_EQ(set.planned_steering(0, tractor), set.horizon()) << static_cast<int>(kind);
    ASSERT_EQ(set.planned_steering(1, trailer), set.horizon());
    EXPECT_DOUBLE_EQ(tractor[0], sample.steering.tractor_rad);
    EXPECT_DOUBLE_EQ(trailer[0], sample.steering.trailer_rad);
    // Node 1 of the plan is what the set falls back to when the next solve is late.
    EXPECT_DOUBLE_EQ(tractor[1], set.shifted_plan().tractor_rad);
    EXPECT_DOUBLE_EQ(trailer[1], set.shifted_plan().trailer_rad);
    double two[2];
    EXPECT_EQ(set.planned_steering(0, two), 2);
  }
}

TEST(ControlStackTest, StartTakesThePoseFromTheFixesAndThePathHeading) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  ASSERT_EQ(stack->start(right_of_path(), {0.0, 0.0, 0.1, 1.0}), nmhe::NmheStatus::kOk);
  const auto& x = stack->estimate().pose;
  EXPECT_DOUBLE_EQ(x(0), 5.0);
  EXPECT_DOUBLE_EQ(x(4), -0.3);
  EXPECT_NEAR(x(2), 0.0, 1e-12);   // the first line heads east
  EXPECT_NEAR(x(5), -0.1, 1e-12);  // psi = theta - beta
  EXPECT_NEAR(stack->estimate().mu, 0.95, 1e-9);
}

// Behind a drawbar (the vehicle, the rich HIL plant) the measured beta is tractor minus drawbar
// heading and delta_i turns the trailer against the drawbar: the estimator's trailer yaw is the
// axle's track heading theta - beta + eta delta_i, its trailer input -delta_i (sdd.md).
TEST(ControlStackTest, DrawbarJointsGiveTheEstimatorTheTrackHeadingAndTheNegatedTrailerSteering) {
  const auto path = reference::paper_path();
  for (auto joints : {TrailerJoints::kDrawbar, TrailerJoints::kPaperModel}) {
    ControlStackConfig config;
    config.trailer_joints = joints;
    std::string error;
    auto stack = ControlStack::create(path, config, error);
    ASSERT_NE(stack, nullptr) << error;
    const SensorSample steered{0.0, 0.1, 0.1, 1.0};
    ASSERT_EQ(stack->start(right_of_path(), steered), nmhe::NmheStatus::kOk);
    const bool drawbar = joints == TrailerJoints::kDrawbar;
    EXPECT_NEAR(stack->estimate().pose(5), drawbar ? -0.1 + 0.95 * 0.1 : -0.1, 1e-12);
    for (int i = 0; i < 5; ++i) stack->sense_step(steered);
    stack->gps_step(right_of_path_after(1), 0.05);
    EXPECT_NEAR(stack->estimator_estimate().trailer_steering_rad, drawbar ? -0.1 : 0.1, 0.02);
  }
}

// The preview's nodes advance at the ground speed the NMPC predicts with (mu times the filtered
// wheel speed), not at the planned speed: ahead of a slipping vehicle they pull it to the chord.
// Below min_planning_speed_mps both plan at that speed, so the horizon keeps its length.
TEST(ControlStackTest, PreviewNodesAdvanceAtTheEstimatedGroundSpeedAndNoSlowerThanTheMinimum) {
  const auto path = reference::paper_path();
  ControlStackConfig config;
  config.planned_speed_mps = 1.5;
  config.min_planning_speed_mps = 0.8;
  for (double wheel_speed_mps : {1.2, 0.4}) {
    std::string error;
    auto stack = ControlStack::create(path, config, error);
    ASSERT_NE(stack, nullptr) << error;
    ASSERT_EQ(stack->start(right_of_path(), {0.0, 0.0, 0.0, wheel_speed_mps}), nmhe::NmheStatus::kOk);
    stack->control_step(nullptr);
    EXPECT_DOUBLE_EQ(stack->filtered_speed_mps(), wheel_speed_mps);
    const double node_speed_mps = 0.95 * std::max(wheel_speed_mps, 0.8);  // mu starts at 0.95
    const auto tractor = stack->tractor_nodes();
    const auto trailer = stack->trailer_nodes();
    ASSERT_EQ(tractor.size(), 16u);
    EXPECT_NEAR(tractor[15].s_m - tractor[0].s_m, 15 * 0.2 * node_speed_mps, 1e-9) << wheel_speed_mps;
    EXPECT_NEAR(trailer[15].s_m - trailer[0].s_m, 15 * 0.2 * node_speed_mps, 1e-9) << wheel_speed_mps;
  }
  config.min_planning_speed_mps = -0.1;
  std::string error;
  EXPECT_EQ(ControlStack::create(path, config, error), nullptr);
  EXPECT_NE(error.find("minimum planning speed"), std::string::npos) << error;
}

TEST(ControlStackTest, StartWaitsForBothFixes) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  GpsFrame only_tractor;
  only_tractor.tractor = nmhe::PlanarFix{5.0, -0.3};
  EXPECT_EQ(stack->start(only_tractor, SensorChannels::from(straight_ahead())), nmhe::NmheStatus::kInitializing);
  EXPECT_EQ(stack->gps_step(right_of_path(), 0.05), nmhe::NmheStatus::kInitializing);
  EXPECT_EQ(stack->heartbeats().estimator_ticks, 0u);
}

TEST(ControlStackTest, CooperativeExchangeUsesThePartnersPreviousPlan) {
  const auto path = reference::paper_path();
  auto a = make(path, ControllerSetKind::kCooperative);
  auto b = make(path, ControllerSetKind::kCooperative);
  a->start(right_of_path(), straight_ahead());
  a->control_step(nullptr);
  const auto second_a = a->control_step(nullptr);
  // b's first sample holds only the measured steering (a fresh start), a's second the first
  // plans: the exchanged plans change the answer.
  b->start(right_of_path(), straight_ahead());
  const auto first_b = b->control_step(nullptr);
  EXPECT_NE(second_a.steering.trailer_rad, first_b.steering.trailer_rad);
}

TEST(ControlStackTest, OverrunAppliesThePreviousPlanShiftedByOneSample) {
  const auto path = reference::paper_path();
  for (auto kind : kAllSets) {
    auto late = make(path, kind);
    auto on_time = make(path, kind);
    for (auto* stack : {late.get(), on_time.get()}) {
      stack->start(right_of_path(), straight_ahead());
      stack->control_step(nullptr);
      for (int p = 1; p <= 4; ++p) drive_period(*stack, p);
    }
    const SteeringReferences previous_plan_next = late->controllers().shifted_plan();
    const auto fallback = late->control_step_overrun(nullptr);
    const auto solved = on_time->control_step(nullptr);
    EXPECT_EQ(fallback.source, SteeringSource::kShiftedPlan);
    EXPECT_DOUBLE_EQ(fallback.steering.tractor_rad, previous_plan_next.tractor_rad) << static_cast<int>(kind);
    EXPECT_DOUBLE_EQ(fallback.steering.trailer_rad, previous_plan_next.trailer_rad);
    EXPECT_NE(fallback.steering.tractor_rad, solved.steering.tractor_rad);
    EXPECT_DOUBLE_EQ(late->steering_references().tractor_rad, previous_plan_next.tractor_rad);
    // The late solve still ran: its plan is the next fallback, as the on-time one is.
    EXPECT_DOUBLE_EQ(late->controllers().shifted_plan().tractor_rad, on_time->controllers().shifted_plan().tractor_rad);
  }
}

TEST(ControlStackTest, NonFiniteAndMissingChannelsAreRejectedAndCounted) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  SensorChannels bad = SensorChannels::from(straight_ahead());
  bad.hitch_angle_rad = kNaN;
  bad.delta_t_rad.reset();
  bad.speed_mps = 50.0;  // beyond the encoder's range
  const auto commands = stack->sense_step(bad);
  const auto& health = stack->sensor_health();
  EXPECT_EQ(health.rejected.non_finite, 1u);
  EXPECT_EQ(health.rejected.out_of_range, 1u);
  EXPECT_EQ(health.rejected_by_channel[static_cast<std::size_t>(SensorChannel::kHitchAngle)], 1u);
  EXPECT_EQ(health.rejected_by_channel[static_cast<std::size_t>(SensorChannel::kSpeed)], 1u);
  EXPECT_EQ(health.missing_by_channel[static_cast<std::size_t>(SensorChannel::kTractorSteering)], 1u);
  EXPECT_EQ(health.missing_by_channel[static_cast<std::size_t>(SensorChannel::kTrailerSteering)], 0u);
  EXPECT_DOUBLE_EQ(stack->filtered_speed_mps(), 1.0);  // the 50 m/s never reached the filter
  EXPECT_TRUE(std::isfinite(commands.delta_t_rad));    // the loop held its command
  // Only the bad period's channels are gone: the estimate stays finite and on the vehicle.
  for (int i = 0; i < 4; ++i) stack->sense_step(straight_ahead());
  EXPECT_EQ(stack->gps_step(right_of_path_after(1), 0.05), nmhe::NmheStatus::kOk);
  EXPECT_TRUE(stack->estimate().pose.allFinite());
  EXPECT_NEAR(stack->estimate().pose(0), 5.05, 0.05);
}

TEST(ControlStackTest, NonFiniteFixIsRejectedByTheEstimatorAndCounted) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  drive_period(*stack, 1);
  for (int i = 0; i < 5; ++i) stack->sense_step(straight_ahead());
  auto fix = right_of_path_after(2);
  fix.tractor_x_m = kNaN;
  stack->gps_step(fix, 0.05);
  const auto& e = stack->estimator_estimate();
  EXPECT_EQ(e.rejected_this_frame.non_finite, 1u);
  EXPECT_EQ(e.rejected_total.non_finite, 1u);
  EXPECT_TRUE(e.measurement_rejected);
  EXPECT_TRUE(stack->estimate().pose.allFinite());
  EXPECT_NEAR(stack->estimate().pose(0), 5.1, 0.05);
}

TEST(ControlStackTest, DropoutOfOneAntennaAgesItsFixAndDeadReckons) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  for (int p = 1; p <= 6; ++p) {
    for (int i = 0; i < 5; ++i) stack->sense_step(straight_ahead());
    GpsFrame frame = GpsFrame::from(right_of_path_after(p));
    frame.trailer.reset();
    stack->gps_step(frame, 0.05);
  }
  const auto& e = stack->estimator_estimate();
  EXPECT_NEAR(e.trailer_fix_age_s, 0.3, 1e-9);
  EXPECT_NEAR(e.tractor_fix_age_s, 0.0, 1e-12);
  EXPECT_TRUE(e.dead_reckoning);
  EXPECT_GT(e.trailer_position_drms_m, e.tractor_position_drms_m);
}

TEST(ControlStackTest, SelectSwitchesTheActiveSetWarmStarted) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  stack->control_step(nullptr);
  EXPECT_EQ(stack->select(ControllerSetKind::kCentralized), ocp::SolveStatus::kSuccess);
  EXPECT_EQ(stack->active_controller(), ControllerSetKind::kCentralized);
  EXPECT_EQ(stack->controllers().component_count(), 1);
  const auto sample = stack->control_step(nullptr);
  EXPECT_EQ(sample.controller, ControllerSetKind::kCentralized);
  EXPECT_GT(sample.steering.tractor_rad, 0.0);
  EXPECT_EQ(stack->controllers(ControllerSetKind::kCooperative).solve_count(0), 1u);
  EXPECT_EQ(stack->controllers(ControllerSetKind::kCentralized).solve_count(0), 1u);
}

TEST(ControlStackTest, HeldReferencesDriveTheSteeringLoopsWithoutSolving) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  stack->hold_references({0.2, -0.1, ocp::SolveStatus::kSuccess});
  const auto sample = stack->control_step(nullptr);
  EXPECT_EQ(sample.source, SteeringSource::kExternal);
  EXPECT_DOUBLE_EQ(sample.steering.tractor_rad, 0.2);
  EXPECT_EQ(stack->controllers().solve_count(0), 0u);
  const auto commands = stack->sense_step(straight_ahead());
  EXPECT_GT(commands.delta_t_rad, 0.0);  // towards +0.2 from the measured 0
  EXPECT_LT(commands.delta_i_rad, 0.0);
  EXPECT_EQ(stack->release_references(), ocp::SolveStatus::kSuccess);
  EXPECT_EQ(stack->control_step(nullptr).source, SteeringSource::kSolve);
  EXPECT_EQ(stack->controllers().solve_count(0), 1u);
}

TEST(ControlStackTest, SenseStepCommandsTheValveForTheSpeedSetpoint) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  stack->set_speed_setpoint(1.5);
  SensorChannels slow = SensorChannels::from({0.0, 0.0, 0.0, 0.5});
  slow.pedal_position = 0.2;
  const auto commands = stack->sense_step(slow);
  EXPECT_DOUBLE_EQ(commands.speed_setpoint_mps, 1.5);
  EXPECT_GT(commands.pedal_reference, 0.2);  // too slow: more pedal
  EXPECT_GT(commands.valve_voltage_v, 0.0);
  // Without a pedal measurement the cascade holds its output and says why.
  const auto blind = stack->sense_step(straight_ahead());
  EXPECT_EQ(blind.speed_status, lowlevel::LoopStatus::kNonFiniteInput);
  EXPECT_DOUBLE_EQ(blind.valve_voltage_v, commands.valve_voltage_v);
}

TEST(ControlStackTest, HeartbeatsCountEachComponentsSteps) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  for (int p = 1; p <= 4; ++p) drive_period(*stack, p);
  stack->control_step(nullptr);
  stack->control_step_overrun(nullptr);
  const auto h = stack->heartbeats();
  EXPECT_EQ(h.lowlevel_steps, 20u);
  EXPECT_EQ(h.estimator_ticks, 4u);
  EXPECT_EQ(h.control_samples, 2u);
  EXPECT_EQ(h.solver_steps[0], 2u);
  EXPECT_EQ(h.solver_steps[1], 2u);
}

TEST(ControlStackTest, StepsDoNotAllocateAfterStart) {
  const auto path = reference::paper_path();
  for (auto kind : kAllSets) {
    auto stack = make(path, kind);
    stack->start(right_of_path(), straight_ahead());
    stack->control_step(nullptr);
    testing::AllocationCounter counter;
    for (int k = 1; k <= 5; ++k) {
      for (int p = 0; p < 4; ++p) drive_period(*stack, 4 * k + p);
      stack->control_step(nullptr);
    }
    stack->control_step_overrun(nullptr);
    stack->hold_references({0.1, 0.0, ocp::SolveStatus::kSuccess});
    stack->control_step(nullptr);
    stack->release_references();
    stack->select(kind == ControllerSetKind::kCooperative ? ControllerSetKind::kDecentralized
                                                          : ControllerSetKind::kCooperative);
    stack->control_step(nullptr);
    EXPECT_EQ(counter.allocations(), 0u) << static_cast<int>(kind);
  }
}

TEST(ControlStackTest, InvalidConfigurationIsRefused) {
  const auto path = reference::paper_path();
  ControlStackConfig config;
  config.initial_slip = 1.0;  // on the bound: its logit cannot move
  std::string error;
  EXPECT_EQ(ControlStack::create(path, config, error), nullptr);
  EXPECT_NE(error.find("initial slip"), std::string::npos);
  config = {};
  config.estimator.horizon = 1;
  error.clear();
  EXPECT_EQ(ControlStack::create(path, config, error), nullptr);
  EXPECT_NE(error.find("horizon"), std::string::npos);
}

}  // namespace
}  // namespace hitch::control_stack
