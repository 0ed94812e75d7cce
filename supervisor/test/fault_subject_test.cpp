// A second source of a fault already active is an event of its own (campaign run 468 of session
// 2: the tractor's steering sensor froze while the trailer's stuck actuator held sensor_stuck,
// and the judge never saw a sensor_stuck for it).
#include <gtest/gtest.h>

#include <cstring>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

int raised(const SimVehicle& sim, Fault fault, const char* subject) {
  int n = 0;
  for (const auto& e : sim.events) {
    if (e.kind == SupervisorEventKind::kFaultRaised && e.fault == fault && std::strcmp(e.subject, subject) == 0) ++n;
  }
  return n;
}

TEST(FaultSubjectTest, ASecondSubjectOfAnActiveFaultIsRaisedOnceAndTheFirstIsNotRepeated) {
  SimVehicle sim(SupervisorConfig{});
  sim.engage();
  sim.run(2.0);
  const double t0 = sim.t_s;
  sim.trailer_actuator_stuck = true;
  sim.fault = [t0](SupervisorInputs& in, double t) { in.commands.trailer_steering_rad = 0.1 * (t - t0); };
  sim.run(1.5);
  ASSERT_EQ(raised(sim, Fault::kSensorStuck, "trailer_steering"), 1);
  ASSERT_EQ(sim.output.mode, Mode::kSafeStop);
  // During the stop the tractor's steering sensor freezes, at a reading 3.4 degrees from where
  // the stop keeps the steering (as if frozen while the wheels swung through that angle).
  const double frozen_rad = sim.plant.delta_t_rad + 0.06;
  const double t1 = sim.t_s;
  sim.fault = [t0, frozen_rad](SupervisorInputs& in, double t) {
    in.commands.trailer_steering_rad = 0.1 * (t - t0);
    in.measured.tractor_steering_rad = frozen_rad;
  };
  sim.run(2.0);
  EXPECT_EQ(raised(sim, Fault::kSensorStuck, "trailer_steering"), 1);
  EXPECT_EQ(raised(sim, Fault::kSensorStuck, "tractor_steering"), 1);
  const SupervisorEvent* second = nullptr;
  for (const auto& e : sim.events) {
    if (e.kind == SupervisorEventKind::kFaultRaised && e.fault == Fault::kSensorStuck &&
        std::strcmp(e.subject, "tractor_steering") == 0) second = &e;
  }
  ASSERT_NE(second, nullptr);
  EXPECT_GT(second->t_s, t1);
}

}  // namespace
}  // namespace hitch::supervisor::test
