// After create(), step() never touches the heap: not in the healthy path, not while faults
// are raised, held and released, not through a safe stop, not draining events.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "supervisor/supervisor.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::supervisor {
namespace {

SupervisorInputs healthy_inputs() {
  SupervisorInputs in;
  for (auto& gps : in.gps) {
    gps.has_fix = true;
    gps.fix_age_s = 0.02;
    gps.quality = contracts::FixQuality::kRtkFixed;
  }
  in.estimator.present = true;
  in.estimator.status = EstimatorStatus::kOk;
  in.estimator.tractor_position_drms_m = 0.03;
  in.estimator.trailer_position_drms_m = 0.03;
  in.solvers[0].present = true;
  in.solvers[1].present = true;
  in.measured.speed_mps = 1.0;
  in.commands.speed_setpoint_mps = 1.0;
  in.can.present = true;
  in.can.messages[0].present = true;
  in.can.messages[0].age_s = 0.01;
  in.components[0].present = true;
  in.components[0].health.state = rt::LifecycleState::active;
  return in;
}

TEST(SupervisorAllocationTest, StepNeverAllocatesAfterCreate) {
  SupervisorConfig config;
  config.health.components.push_back(HealthComponentConfig{"estimator", 0.2, 0.5, FaultAction::kSafeStop});
  config.can.messages.push_back(CanMessageConfig{"SteeringReport", 0.3, FaultAction::kSafeStop});
  config.resume_required = false;
  std::string error;
  auto supervisor = Supervisor::create(config, error);
  ASSERT_TRUE(supervisor) << error;
  SupervisorInputs in = healthy_inputs();
  std::array<SupervisorEvent, Supervisor::kEventCapacity> drained{};
  std::size_t events = 0;
  std::size_t modes_seen = 0;
  Mode last = Mode::kIdle;
  SupervisorOutput out;

  testing::AllocationCounter counter;
  for (int k = 0; k < 3000; ++k) {
    const double t_s = 0.01 * k;
    in.operator_input = OperatorInput{};
    in.operator_input.engage = k == 1;
    if (k % 20 == 0) {
      ++in.estimator.heartbeat;
      ++in.solvers[0].heartbeat;
      ++in.solvers[1].heartbeat;
      ++in.components[0].health.steps;
    }
    in.estimator.tractor_x_m = t_s;
    // Faults come and go: overruns, a GPS dropout, NaN speed, bus-off, an acknowledge.
    in.solvers[0].overrun = k > 500 && k < 700;
    in.gps[0].fix_age_s = (k > 900 && k < 1100) ? 0.01 * (k - 900) : 0.02;
    // The plant follows the commands in force.
    // In SAFE_STOP the safe-stop controller's steering comes back a step later.
    in.safe_stop = {out.safe_stop_active, 0.002 * (k % 7), 0.0};
    in.measured.tractor_steering_rad = out.safe_stop_active ? in.safe_stop.tractor_steering_rad : out.tractor_steering_cmd_rad;
    in.measured.speed_mps = (k == 1500) ? NAN : std::min(1.0, out.speed_limit_mps);
    in.can.bus_off = k > 2000 && k < 2010;
    in.operator_input.acknowledge = k == 2500;
    out = supervisor->step(in, t_s);
    if (out.mode != last) {
      ++modes_seen;
      last = out.mode;
    }
    while (events < drained.size() && supervisor->pop_event(drained[events])) ++events;
    if (events == drained.size()) events = 0;
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_GE(modes_seen, 4u) << "the run must go through transitions to prove anything";
}

TEST(SupervisorAllocationTest, EventRingOverflowIsCountedNotSilent) {
  EventRing<4> ring;
  SupervisorEvent e;
  for (int i = 0; i < 6; ++i) {
    e.t_s = i;
    ring.push(e);
  }
  EXPECT_EQ(ring.size(), 4u);
  EXPECT_EQ(ring.dropped(), 2u);
  ASSERT_TRUE(ring.pop(e));
  EXPECT_DOUBLE_EQ(e.t_s, 0.0);
}

}  // namespace
}  // namespace hitch::supervisor
