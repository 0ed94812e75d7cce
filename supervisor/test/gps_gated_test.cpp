// Fixes that keep arriving while the estimator gates every one out (campaign runs 24, 156, 320,
// 410, 496 of session 2: a degraded receiver's fixes rejected as jumps for tens of seconds, the
// estimate drifting past the corridor with its drms still under 0.3 m).
#include <gtest/gtest.h>

#include "supervisor/test/sim_vehicle.hpp"

namespace hitch::supervisor::test {
namespace {

// The estimator's accepted-fix age: restarts on every GPS tick unless `gated` says otherwise.
struct AcceptedFixes {
  std::array<double, kBodies> age_s{0.0, 0.0};
  void tick(SupervisorInputs& in, bool tractor_gated) {
    const bool fix_tick = in.gps[0].fix_age_s == 0.0;
    age_s[0] = fix_tick && !tractor_gated ? 0.0 : age_s[0] + SimVehicle::kDt;
    age_s[1] = in.gps[1].fix_age_s == 0.0 ? 0.0 : age_s[1] + SimVehicle::kDt;
    in.estimator.accepted_fix_age_s = age_s;
    in.gps[0].jump_rejected = fix_tick && tractor_gated;
  }
};

TEST(GpsGatedTest, FixesGatedOutForLostTimeSafeStopAsLost) {
  SimVehicle sim(SupervisorConfig{});
  auto fixes = std::make_shared<AcceptedFixes>();
  double gated_from_s = 1e9;
  sim.fault = [fixes, &gated_from_s](SupervisorInputs& in, double t) { fixes->tick(in, t >= gated_from_s); };
  sim.engage();
  sim.run(3.0);
  gated_from_s = sim.t_s;
  sim.run(SupervisorConfig{}.gps.lost_s + 0.5);
  const SupervisorEvent* jump = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kGpsJump);
  const SupervisorEvent* lost = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kGpsLost);
  ASSERT_NE(jump, nullptr);
  ASSERT_NE(lost, nullptr);
  EXPECT_NEAR(lost->t_s - gated_from_s, SupervisorConfig{}.gps.lost_s, 0.06);
  EXPECT_STREQ(lost->subject, "tractor");
  EXPECT_EQ(sim.output.mode, Mode::kSafeStop);
}

TEST(GpsGatedTest, AShortJumpIsRiddenThroughInTheNominalMode) {
  SimVehicle sim(SupervisorConfig{});
  auto fixes = std::make_shared<AcceptedFixes>();
  double gated_from_s = 1e9;
  sim.fault = [fixes, &gated_from_s](SupervisorInputs& in, double t) {
    fixes->tick(in, t >= gated_from_s && t < gated_from_s + 1.5);
  };
  sim.engage();
  sim.run(3.0);
  gated_from_s = sim.t_s;
  sim.run(3.0);
  EXPECT_NE(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kGpsJump), nullptr);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kGpsLost), nullptr);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative) << "back in the nominal mode once the fixes are accepted again";
  const SupervisorEvent* dead_reckoning = sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kGpsDropout);
  ASSERT_NE(dead_reckoning, nullptr) << "1.5 s of gated fixes is dead reckoning: degraded like a dropout";
  EXPECT_NEAR(dead_reckoning->t_s - gated_from_s, SupervisorConfig{}.gps.dropout_s, 0.06);
}

TEST(GpsGatedTest, AnEstimatorThatDoesNotReportAcceptedAgesIsJudgedByTheReceiverAlone) {
  SimVehicle sim(SupervisorConfig{});
  sim.fault = [](SupervisorInputs& in, double) { in.estimator.accepted_fix_age_s = {kNever, kNever}; };
  sim.engage();
  sim.run(5.0);
  EXPECT_EQ(sim.first_event(SupervisorEventKind::kFaultRaised, Fault::kGpsLost), nullptr);
  EXPECT_EQ(sim.output.mode, Mode::kCooperative);
}

}  // namespace
}  // namespace hitch::supervisor::test
