// The actuator ECUs' own reports (SupervisorInputs::actuators: the DBC's ActuatorState and
// NodeState, the feedback's age), and the response test that must still catch a stuck
// actuator whose node says nothing.
#include <gtest/gtest.h>

#include <cstring>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

constexpr std::size_t kTrailer = static_cast<std::size_t>(ActuatorSlot::kTrailerSteering);

// Every node reports, fresh and healthy, unless `edit` changes it.
void healthy_nodes(SupervisorInputs& in) {
  for (auto& node : in.actuators) {
    node.present = true;
    node.node_reports_fault = false;
    node.holding = false;
    node.age_s = 0.01;
  }
}

struct Engaged {
  explicit Engaged(const SupervisorConfig& config = SupervisorConfig{}) : sim(config) {
    sim.fault = [](SupervisorInputs& in, double) { healthy_nodes(in); };
    sim.engage();
    sim.run(3.0);
  }
  SimVehicle sim;
};

TEST(ActuatorNodeTest, NodeReportingFaultSafeStopsAfterItsDebounce) {
  Engaged e;
  ASSERT_EQ(e.sim.output.mode, Mode::kCooperative);
  const double t0 = e.sim.t_s;
  e.sim.fault = [](SupervisorInputs& in, double) {
    healthy_nodes(in);
    in.actuators[kTrailer].node_reports_fault = true;
  };
  e.sim.run(0.5);
  const SupervisorEvent* raised = e.sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorMismatch);
  ASSERT_NE(raised, nullptr);
  EXPECT_LE(raised->t_s - t0, SupervisorConfig{}.actuator.node_fault_s + 2 * SimVehicle::kDt);
  EXPECT_STREQ(raised->subject, "trailer_steering");
  EXPECT_EQ(e.sim.output.mode, Mode::kSafeStop);
}

TEST(ActuatorNodeTest, HoldingNodeIsAFaultOfItsOwn) {
  Engaged e;
  e.sim.fault = [](SupervisorInputs& in, double) {
    healthy_nodes(in);
    in.actuators[static_cast<std::size_t>(ActuatorSlot::kSpeedValve)].holding = true;
  };
  e.sim.run(0.1);
  const SupervisorEvent* raised = e.sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorHolding);
  ASSERT_NE(raised, nullptr);
  EXPECT_STREQ(raised->subject, "speed_valve");
  EXPECT_EQ(e.sim.output.mode, Mode::kSafeStop);
  EXPECT_EQ(e.sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorMismatch), nullptr);
}

TEST(ActuatorNodeTest, SilentFeedbackIsALostMessageNotAStuckActuator) {
  Engaged e;
  const double t0 = e.sim.t_s;
  e.sim.trailer_actuator_stuck = true;  // the held reading does not move either
  e.sim.fault = [t0](SupervisorInputs& in, double t) {
    healthy_nodes(in);
    in.actuators[kTrailer].age_s = t - t0;
    in.commands.trailer_steering_rad = 0.1 * (t - t0);
  };
  e.sim.run(1.5);
  const SupervisorEvent* lost = e.sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kCanMessageLost);
  ASSERT_NE(lost, nullptr);
  EXPECT_STREQ(lost->subject, "trailer_steering");
  EXPECT_NEAR(lost->t_s - t0, 0.3, 0.02);
  EXPECT_EQ(e.sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorMismatch), nullptr);
}

TEST(ActuatorNodeTest, HealthyNodesOverCurvesRaiseNothing) {
  Engaged e;
  for (int k = 0; k < 150; ++k) {
    e.sim.tractor_steer_cmd_rad = 0.15 * std::sin(0.5 * e.sim.t_s);
    e.sim.run(SimVehicle::kControlPeriod);
  }
  EXPECT_EQ(e.sim.output.mode, Mode::kCooperative);
  for (const auto& ev : e.sim.events) {
    EXPECT_NE(ev.kind, SupervisorEventKind::kFaultRaised) << to_string(ev.fault) << " at " << ev.t_s;
  }
}

TEST(ActuatorNodeTest, ReportsAreIgnoredWhenAbsentOrIdle) {
  SimVehicle sim(SupervisorConfig{});
  sim.fault = [](SupervisorInputs& in, double) {
    for (auto& node : in.actuators) {
      node.present = false;
      node.node_reports_fault = true;  // what an unfilled slot must not be read as
      node.holding = true;
    }
  };
  sim.engage();
  sim.run(2.0);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorMismatch), nullptr);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorHolding), nullptr);
}

// The PXI's actuator_stuck freezes the cylinder AND makes the node report; a cylinder that
// freezes while its node still says "active" must be caught from the response alone.
TEST(ActuatorNodeTest, StuckActuatorWhoseNodeReportsHealthyIsCaughtWithin1sOf2Degrees) {
  Engaged e;
  const double t0 = e.sim.t_s;
  const double stuck_rad = e.sim.plant.delta_i_rad;
  e.sim.trailer_actuator_stuck = true;
  e.sim.fault = [t0](SupervisorInputs& in, double t) {
    healthy_nodes(in);
    in.commands.trailer_steering_rad = 0.1 * (t - t0);
  };
  e.sim.run(2.0);
  const SupervisorEvent* raised = e.sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kActuatorMismatch);
  ASSERT_NE(raised, nullptr);
  const double differs_at_s = t0 + (2.0 * kDeg + stuck_rad) / 0.1;
  EXPECT_LE(raised->t_s, differs_at_s + 1.0);
  EXPECT_STREQ(raised->subject, "trailer_steering");
}

}  // namespace
}  // namespace hitch::supervisor::test
