// The judge's reference for a stuck hitch-angle sensor: the potentiometer measures beta at RJ1
// (theta - psi + delta_i on the drawbar trailer), so the detection budget starts when that
// moves 2 deg from its value at onset, not when eq. (1)'s theta - psi does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "hil/run/fault_injector.hpp"
#include "hil/run/fault_judge.hpp"
#include "hil/run/true_signal.hpp"

namespace hitch::hil {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTick_s = 0.01;

FaultSpec stuck_hitch_sensor() {
  FaultSpec f;
  f.kind = FaultKind::kSensorStuck;
  f.sensor = SensorSignal::kHitchAngle;
  f.at_s = 1.0;
  f.duration_s = 9.0;
  return f;
}

PlantState truth_with(double theta_minus_psi_rad, double delta_i_rad) {
  PlantState s;
  s.pose(2) = 0.3;
  s.pose(5) = 0.3 - theta_minus_psi_rad;
  s.delta_i_rad = delta_i_rad;
  return s;
}

// 10 s of ticks with no supervisor event; the truth from `at(t_s)`; the sensor's stuck
// reading (NaN: no sensor device, the judge falls back to the truth at onset).
template <typename Truth>
FaultOutcome judge_undetected(Truth at, double stuck_reading = std::numeric_limits<double>::quiet_NaN(),
                              const FaultSpec& fault = stuck_hitch_sensor()) {
  const std::vector<FaultSpec> faults{fault};
  FaultInjector injector(faults);
  FaultJudge judge(faults, JudgeTiming{});
  for (int tick = 0; tick <= 1000; ++tick) {
    const double t_s = tick * kTick_s;
    const PlantState truth = at(t_s);
    injector.begin_tick(t_s);
    injector.hold_at_onset(truth);
    if (injector.active(0)) judge.stuck_reading(0, stuck_reading);
    judge.observe_tick(t_s, injector, truth, ActuatorCommand{}, {});
  }
  return judge.judge(injector, {}, {}, 10.0).front();
}

TEST(FaultJudgeTest, TheHitchAngleReferenceIsBetaAtRj1) {
  EXPECT_NEAR(true_hitch_angle_at_rj1_rad(truth_with(0.1, 0.05)), 0.15, 1e-12);
  EXPECT_NEAR(true_sensor_value(SensorSignal::kHitchAngle, truth_with(-0.2, 0.0)), -0.2, 1e-12);
}

TEST(FaultJudgeTest, StuckHitchSensorMattersWhenBetaMovesThoughThetaMinusPsiStaysPut) {
  // The trailer steers 0 -> 5 deg from 2 s on at 1 deg/s with the bodies' headings fixed:
  // beta at RJ1 passes 2 deg away from its onset value at 4 s.
  const auto outcome = judge_undetected([](double t_s) {
    return truth_with(1.0 * kDeg, std::clamp(t_s - 2.0, 0.0, 5.0) * kDeg);
  });
  EXPECT_TRUE(outcome.detection_required) << outcome.why_not_required;
  EXPECT_NEAR(outcome.budget_from_s, 4.0, 0.02);
  EXPECT_TRUE(outcome.missed);
}

TEST(FaultJudgeTest, StuckHitchSensorDoesNotMatterWhenOnlyThetaMinusPsiMovesWithTheTrailerSteering) {
  // theta - psi goes 0 -> -4 deg while delta_i goes 0 -> +4 deg: beta at RJ1 stays 0, the
  // frozen reading is still right.
  const auto outcome = judge_undetected([](double t_s) {
    const double ramp_rad = std::clamp(t_s - 2.0, 0.0, 4.0) * kDeg;
    return truth_with(-ramp_rad, ramp_rad);
  });
  EXPECT_FALSE(outcome.detection_required);
  EXPECT_FALSE(outcome.missed);
  EXPECT_NE(outcome.why_not_required.find("never mattered"), std::string::npos) << outcome.why_not_required;
}

TEST(FaultJudgeTest, AStuckSensorLiveAgainBeforeItsBudgetRanOutIsNotMissed) {
  // Stuck from 1 s to 7 s; beta rises at 1 deg/s from `rises_s` on and is 2 deg from the frozen
  // reading 2 s later: at 4.5 s (the budget would end at 7.5 s, after the sensor came back) or
  // at 3 s (it ends at 6 s, while the reading is still stuck). Neither is detected.
  FaultSpec fault = stuck_hitch_sensor();
  fault.duration_s = 6.0;
  const auto rising_from = [&](double rises_s) {
    return judge_undetected([=](double t_s) { return truth_with(std::clamp(t_s - rises_s, 0.0, 5.0) * kDeg, 0.0); },
                            std::numeric_limits<double>::quiet_NaN(), fault);
  };
  const auto late = rising_from(2.5);
  EXPECT_TRUE(late.detection_required) << late.why_not_required;
  EXPECT_NEAR(late.budget_from_s, 4.5, 0.02);
  EXPECT_FALSE(late.missed);
  const auto early = rising_from(1.0);
  EXPECT_TRUE(early.detection_required) << early.why_not_required;
  EXPECT_NEAR(early.budget_from_s, 3.0, 0.02);
  EXPECT_TRUE(early.missed);
}

TEST(FaultJudgeTest, StuckValueIsWhatTheSensorKeepsReportingNotTheTruthAtOnset) {
  // The frozen reading is 1.5 deg above beta at onset (quantisation and noise). beta rising at
  // 1 deg/s from 2 s is 2 deg from that reading only at 5.5 s; falling, already at 2.5 s.
  const double onset_rad = 1.0 * kDeg;
  const double reading_rad = onset_rad + 1.5 * kDeg;
  const auto rising = judge_undetected([&](double t_s) {
    return truth_with(onset_rad + std::clamp(t_s - 2.0, 0.0, 6.0) * kDeg, 0.0);
  }, reading_rad);
  EXPECT_TRUE(rising.detection_required);
  EXPECT_NEAR(rising.budget_from_s, 5.5, 0.02);
  const auto falling = judge_undetected([&](double t_s) {
    return truth_with(onset_rad - std::clamp(t_s - 2.0, 0.0, 6.0) * kDeg, 0.0);
  }, reading_rad);
  EXPECT_TRUE(falling.detection_required);
  EXPECT_NEAR(falling.budget_from_s, 2.5, 0.02);
}

// A tractor solve slowed by 350 ms from 1.00 s: the samples released every 0.2 s from 1.16 s
// (the next after the onset) miss at their deadline (1.26 s), by a cycle slip (1.36 s) and at
// the deadline of the next released sample (1.66 s). The 3-sample budget starts at 1.16 s.
FaultOutcome judge_overrun_detected_at(double detected_at_s) {
  FaultSpec f;
  f.kind = FaultKind::kSolverOverrun;
  f.component = GraphComponent::kTractor;
  f.at_s = 1.0;
  f.duration_s = 5.0;
  f.extra_ms = 350.0;
  const std::vector<FaultSpec> faults{f};
  FaultInjector injector(faults);
  FaultJudge judge(faults, JudgeTiming{});
  for (int tick = 0; tick <= 300; ++tick) {
    const double t_s = tick * kTick_s;
    injector.begin_tick(t_s);
    std::array<bool, kGraphComponents> missed{};
    missed[static_cast<std::size_t>(GraphComponent::kTractor)] = tick == 126 || tick == 136 || tick == 166;
    judge.observe_tick(t_s, injector, PlantState{}, ActuatorCommand{}, missed);
  }
  supervisor::SupervisorEvent raised;
  raised.kind = supervisor::SupervisorEventKind::kFaultRaised;
  raised.t_s = detected_at_s;
  raised.monitor = "solver_monitor";
  raised.has_fault = true;
  raised.fault = supervisor::Fault::kSolverOverrun;
  raised.subject = "tractor";
  return judge.judge(injector, {raised}, {}, 3.0).front();
}

TEST(FaultJudgeTest, OverrunBudgetCountsSamplesFromTheFirstSampleTheFaultSlows) {
  const FaultOutcome on_third_miss = judge_overrun_detected_at(1.66);
  EXPECT_TRUE(on_third_miss.detection_required);
  EXPECT_NEAR(on_third_miss.budget_from_s, 1.16, 1e-9);
  EXPECT_NEAR(on_third_miss.budget_s, 0.6, 1e-9);
  EXPECT_FALSE(on_third_miss.missed);
  // Past three samples of the first slowed one (1.76 s) is late.
  EXPECT_TRUE(judge_overrun_detected_at(1.80).missed);
}

// A 1.4 m jump of both antennas while their receivers report a single fix of sigma 1.33 m is
// inside what they say of themselves: not required. Without the degraded fix it is.
FaultOutcome judge_jump(bool degraded) {
  std::vector<FaultSpec> faults;
  FaultSpec jump;
  jump.kind = FaultKind::kGpsJump;
  jump.antenna = Antenna::kBoth;
  jump.at_s = 2.0;
  jump.duration_s = 2.0;
  jump.offset_m = 1.4;
  faults.push_back(jump);
  if (degraded) {
    FaultSpec d;
    d.kind = FaultKind::kGpsDegraded;
    d.antenna = Antenna::kBoth;
    d.at_s = 1.0;
    d.duration_s = 5.0;
    d.fix = contracts::FixRank::kSingle;
    d.sigma_m = 1.33;
    faults.push_back(d);
  }
  FaultInjector injector(faults);
  FaultJudge judge(faults, JudgeTiming{});
  for (int tick = 0; tick <= 600; ++tick) {
    injector.begin_tick(tick * kTick_s);
    judge.observe_tick(tick * kTick_s, injector, PlantState{}, ActuatorCommand{}, {});
  }
  return judge.judge(injector, {}, {}, 6.0).front();
}

TEST(FaultJudgeTest, AJumpWithinThreeSigmaOfAReportedDegradedFixNeedNotBeDetected) {
  const FaultOutcome within = judge_jump(true);
  EXPECT_FALSE(within.detection_required);
  EXPECT_FALSE(within.missed);
  const FaultOutcome alone = judge_jump(false);
  EXPECT_TRUE(alone.detection_required);
  EXPECT_TRUE(alone.missed);  // nothing detected it
}

TEST(FaultJudgeTest, EverySupervisorFaultDetectsAScenarioKindOrNone) {
  std::vector<FaultKind> covered;
  for (int i = 0; i < supervisor::kFaultCount; ++i) {
    const auto kind = injected_kind_of(supervisor::to_string(static_cast<supervisor::Fault>(i)));
    if (kind && std::find(covered.begin(), covered.end(), *kind) == covered.end()) covered.push_back(*kind);
  }
  EXPECT_EQ(injected_kind_of("can_message_lost"), FaultKind::kCanLoss);
  EXPECT_EQ(injected_kind_of("gps_lost"), FaultKind::kGpsDropout);
  EXPECT_EQ(injected_kind_of("actuator_mismatch"), FaultKind::kActuatorStuck);
  EXPECT_EQ(injected_kind_of("sensor_stuck"), FaultKind::kSensorStuck);
  EXPECT_EQ(injected_kind_of("watchdog"), FaultKind::kComponentCrash);
  EXPECT_EQ(injected_kind_of("tracking_corridor"), std::nullopt);
  EXPECT_EQ(injected_kind_of("no_such_fault"), std::nullopt);
  // Every injectable kind but sensor_noise (reported only through its effect on the estimate).
  EXPECT_EQ(covered.size(), static_cast<std::size_t>(kFaultKindCount - 1));
  EXPECT_EQ(std::find(covered.begin(), covered.end(), FaultKind::kSensorNoise), covered.end());
}

TEST(FaultJudgeTest, ARestartAndARefusedRestartAnswerAComponentCrash) {
  supervisor::SupervisorEvent restart;
  restart.kind = supervisor::SupervisorEventKind::kComponentRestart;
  restart.reason = "watchdog";
  EXPECT_EQ(injected_kind_of(restart), FaultKind::kComponentCrash);
  supervisor::SupervisorEvent refused;
  refused.kind = supervisor::SupervisorEventKind::kRequestRefused;
  refused.reason = "restart_limit";
  EXPECT_EQ(injected_kind_of(refused), FaultKind::kComponentCrash);
  // An operator request a held GPS fault refuses answers that fault's kind.
  refused.reason = "gps_lost";
  refused.has_fault = true;
  refused.fault = supervisor::Fault::kGpsLost;
  EXPECT_EQ(injected_kind_of(refused), FaultKind::kGpsDropout);
  supervisor::SupervisorEvent engaged;
  engaged.kind = supervisor::SupervisorEventKind::kModeChange;
  engaged.reason = "engaged";
  EXPECT_EQ(injected_kind_of(engaged), std::nullopt);
}

}  // namespace
}  // namespace hitch::hil
