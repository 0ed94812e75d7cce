// The safe-stop component through its ports, as the runtime steps it after the supervisor:
// the supervisor's command passes through while tracking, the stop's steering replaces it in
// SAFE_STOP (and goes back to the supervisor), the held steering in STOPPED, a non-finite
// hold leaves the supervisor's references and says so, and no step allocates.
#include "components/safe_stop/safe_stop_component.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <limits>

#include "tests/support/allocation_counter.hpp"

namespace hitch::safe_stop {
namespace {

using supervisor::Mode;
using vehicle_ports::ActuatorCommandSample;
using vehicle_ports::EstimateSample;

constexpr std::int64_t kTick_ns = 10'000'000;
const std::array<reference::SegmentSpec, 1> kStraight{reference::SegmentSpec::line(60.0)};

class SafeStopComponentTest : public ::testing::Test {
 protected:
  // The straight is a constant create() accepts; value() reports a refusal as the test's failure.
  SafeStopComponentTest() : path_(reference::Path::create({0.0, 0.0, 0.0}, kStraight, path_error_).value()) {
    setup_.path = &path_;
    component_ = std::make_unique<SafeStopComponent>(setup_);
    component_->supervision.connect_for_replay();
    component_->estimate.connect_for_replay();
    component_->command_in.connect_for_replay();
  }

  void SetUp() override {
    ASSERT_EQ(component_->configure(YAML::Node(), 0), rt::ReturnCode::ok);
    ASSERT_EQ(component_->activate(), rt::ReturnCode::ok);
  }

  // One tick: the supervisor's output and command of this tick, the estimated pose.
  void step(const supervisor::SupervisorOutput& supervision, const EstimateSample& estimate,
            const ActuatorCommandSample& command) {
    ++tick_;
    const std::int64_t now = static_cast<std::int64_t>(tick_) * kTick_ns;
    component_->supervision.inject(&supervision, now, tick_, now);
    component_->estimate.inject(&estimate, now, tick_, now);
    component_->command_in.inject(&command, now, tick_, now);
    rt::StepContext context;
    context.tick = tick_;
    context.now_ns = now;
    context.period_ns = kTick_ns;
    context.deadline_ns = now + 1'000'000;
    result_ = component_->run_step(context);
  }

  const ActuatorCommandSample& out() const {
    return *static_cast<const ActuatorCommandSample*>(component_->command.staged_bytes());
  }
  const supervisor::SafeStopSteeringInput& steering() const {
    return *static_cast<const supervisor::SafeStopSteeringInput*>(component_->steering.staged_bytes());
  }

  static supervisor::SupervisorOutput in_mode(Mode mode) {
    supervisor::SupervisorOutput s;
    s.mode = mode;
    return s;
  }
  // Tractor at x = 10 m, `offset_m` to the left of the straight path, heading along it.
  static EstimateSample pose(double offset_m) {
    EstimateSample e;
    e.started = true;
    e.state[0] = 10.0;
    e.state[1] = offset_m;
    e.state[2] = 0.0;
    return e;
  }
  static ActuatorCommandSample tracking_command() {
    ActuatorCommandSample c;
    c.tractor_steer_rad = 0.05;
    c.trailer_steer_rad = -0.02;
    c.reference_tractor_rad = 0.06;
    c.reference_trailer_rad = -0.03;
    c.valve_percent = 40.0;
    c.speed_setpoint_mps = 1.0;
    c.enable = true;
    c.references_valid = true;
    c.status = ocp::SolveStatus::kSuccess;
    return c;
  }

  std::string path_error_;
  reference::Path path_;
  vehicle_ports::VehicleSetup setup_;
  std::unique_ptr<SafeStopComponent> component_;
  std::uint64_t tick_ = 0;
  rt::ReturnCode result_ = rt::ReturnCode::ok;
};

TEST_F(SafeStopComponentTest, WhileTrackingTheSupervisorsCommandPassesThroughUnchanged) {
  const ActuatorCommandSample in = tracking_command();
  step(in_mode(Mode::kCooperative), pose(0.3), in);
  ASSERT_EQ(result_, rt::ReturnCode::ok);
  EXPECT_EQ(out().tractor_steer_rad, in.tractor_steer_rad);
  EXPECT_EQ(out().trailer_steer_rad, in.trailer_steer_rad);
  EXPECT_EQ(out().reference_tractor_rad, in.reference_tractor_rad);
  EXPECT_EQ(out().reference_trailer_rad, in.reference_trailer_rad);
  EXPECT_EQ(out().valve_percent, in.valve_percent);
  EXPECT_EQ(out().speed_setpoint_mps, in.speed_setpoint_mps);
  EXPECT_TRUE(out().enable);
  EXPECT_EQ(out().status, ocp::SolveStatus::kSuccess);
  EXPECT_FALSE(steering().present);
}

TEST_F(SafeStopComponentTest, InSafeStopItSteersBackTowardsThePathAndTellsTheSupervisor) {
  ActuatorCommandSample in = tracking_command();
  in.valve_percent = 12.0;  // the supervisor's ramp sets the speed; the component keeps it
  in.speed_setpoint_mps = 0.4;
  step(in_mode(Mode::kSafeStop), pose(0.5), in);
  ASSERT_EQ(result_, rt::ReturnCode::ok);
  // Left of the path, heading along it: the pure pursuit steers right (negative), bounded.
  EXPECT_LT(out().tractor_steer_rad, -0.01);
  EXPECT_GT(out().tractor_steer_rad, -setup_.supervisor.constraints.steering_bound_rad[0] - 1e-12);
  EXPECT_EQ(out().reference_tractor_rad, out().tractor_steer_rad);
  EXPECT_EQ(out().reference_trailer_rad, out().trailer_steer_rad);
  EXPECT_TRUE(out().references_valid);
  EXPECT_EQ(out().status, ocp::SolveStatus::kSuccess);
  EXPECT_EQ(out().valve_percent, 12.0);
  EXPECT_EQ(out().speed_setpoint_mps, 0.4);
  EXPECT_TRUE(steering().present);
  EXPECT_EQ(steering().tractor_steering_rad, out().tractor_steer_rad);
  EXPECT_EQ(steering().trailer_steering_rad, out().trailer_steer_rad);
}

TEST_F(SafeStopComponentTest, AnEmergencyStopSteersStraight) {
  supervisor::SupervisorOutput s = in_mode(Mode::kSafeStop);
  s.safe_stop.emergency = true;
  step(s, pose(0.5), tracking_command());
  ASSERT_EQ(result_, rt::ReturnCode::ok);
  EXPECT_EQ(out().tractor_steer_rad, 0.0);
  EXPECT_EQ(out().trailer_steer_rad, 0.0);
  EXPECT_TRUE(steering().present);
}

TEST_F(SafeStopComponentTest, InStoppedTheSteeringTheSupervisorHoldsIsSent) {
  supervisor::SupervisorOutput s = in_mode(Mode::kStopped);
  s.safe_stop.held_tractor_steering_rad = 0.1;
  s.safe_stop.held_trailer_steering_rad = -0.05;
  step(s, pose(0.0), tracking_command());
  ASSERT_EQ(result_, rt::ReturnCode::ok);
  EXPECT_EQ(out().tractor_steer_rad, 0.1);
  EXPECT_EQ(out().trailer_steer_rad, -0.05);
  EXPECT_EQ(out().reference_tractor_rad, 0.1);
  EXPECT_FALSE(steering().present);
}

TEST_F(SafeStopComponentTest, ANonFiniteHeldSteeringKeepsTheSupervisorsReferencesAndSaysSo) {
  supervisor::SupervisorOutput s = in_mode(Mode::kStopped);
  s.safe_stop.held_tractor_steering_rad = std::numeric_limits<double>::quiet_NaN();
  const ActuatorCommandSample in = tracking_command();
  step(s, pose(0.0), in);
  ASSERT_EQ(result_, rt::ReturnCode::ok);
  EXPECT_EQ(out().tractor_steer_rad, in.tractor_steer_rad);
  EXPECT_EQ(out().trailer_steer_rad, in.trailer_steer_rad);
  EXPECT_EQ(out().status, ocp::SolveStatus::kNonFiniteInput);
}

TEST_F(SafeStopComponentTest, StepsThroughEveryModeWithoutAllocating) {
  const ActuatorCommandSample in = tracking_command();
  step(in_mode(Mode::kCooperative), pose(0.2), in);  // warm: first samples latched
  testing::AllocationCounter counter;
  for (int k = 0; k < 50; ++k) step(in_mode(Mode::kCooperative), pose(0.2), in);
  for (int k = 0; k < 50; ++k) step(in_mode(Mode::kSafeStop), pose(0.2 - 0.004 * k), in);
  for (int k = 0; k < 50; ++k) step(in_mode(Mode::kStopped), pose(0.0), in);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(result_, rt::ReturnCode::ok);
}

}  // namespace
}  // namespace hitch::safe_stop
