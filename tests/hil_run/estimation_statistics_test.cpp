// summary.json's estimation figures on constructed samples, and the estimator's arrival-cost
// resets reaching events.jsonl.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

#include "hil/run/estimation_statistics.hpp"
#include "hil/run/fault_injector.hpp"
#include "hil/run/run_events.hpp"
#include "hil/run/run_recorder.hpp"

namespace hitch::hil {
namespace estimation_statistics_local {  // named, not anonymous: unity builds merge this target's files

constexpr double kDt = 0.2;

std::array<SlipObservation, 3> slips(double mu_est, double mu_true, double kappa_est, double kappa_true,
                                     double std_dev = 0.01) {
  return {SlipObservation{mu_est, std_dev, mu_true}, SlipObservation{kappa_est, std_dev, kappa_true},
          SlipObservation{0.9, std_dev, 0.9}};
}

TEST(EstimationStatisticsTest, KappaRmsCountsOnlyCurvesFromFiveSecondsAfterTheirStart) {
  EstimationStatistics s;
  int t = 0;
  auto time = [&] { return kDt * t++; };
  for (int i = 0; i < 50; ++i) s.observe(time(), false, slips(0.9, 0.9, 0.5, 0.8));      // straight: not counted
  for (int i = 0; i < 25; ++i) s.observe(time(), true, slips(0.9, 0.9, 0.5, 0.8));       // first 5 s of the curve
  for (int i = 0; i < 40; ++i) s.observe(time(), true, slips(0.9, 0.9, 0.83, 0.8));      // settled: error 0.03
  for (int i = 0; i < 10; ++i) s.observe(time(), false, slips(0.9, 0.9, 0.5, 0.8));
  for (int i = 0; i < 25; ++i) s.observe(time(), true, slips(0.9, 0.9, 0.5, 0.8));       // the next curve restarts
  for (int i = 0; i < 10; ++i) s.observe(time(), true, slips(0.9, 0.9, 0.79, 0.8));      // error 0.01
  EXPECT_NEAR(s.kappa_rms_curve(), std::sqrt((40 * 0.03 * 0.03 + 10 * 0.01 * 0.01) / 50), 1e-12);
  EXPECT_EQ(s.json()["kappa_rms_curve_samples"], 50);
}

TEST(EstimationStatisticsTest, CoverageIsTheShareOfSamplesFromTwentySecondsWhoseIntervalHoldsTheTruth) {
  EstimationStatistics s;
  for (int i = 0; i < 100; ++i) s.observe(kDt * i, false, slips(0.5, 0.9, 0.5, 0.8));  // before 20 s: ignored
  for (int i = 100; i < 200; ++i) {
    const double std_dev = i < 170 ? 0.05 : 0.01;  // error 0.08: covered while 2 std = 0.1
    s.observe(kDt * i, false, slips(0.82, 0.9, 0.72, 0.8, std_dev));
  }
  s.observe(kDt * 200, false, slips(0.9, 0.9, 0.8, 0.8, std::numeric_limits<double>::quiet_NaN()));  // no interval
  EXPECT_NEAR(s.coverage(0), 70.0 / 101.0, 1e-12);
  EXPECT_NEAR(s.coverage(1), 70.0 / 101.0, 1e-12);
  EXPECT_NEAR(s.coverage(2), 100.0 / 101.0, 1e-12);
  EXPECT_EQ(s.json()["coverage_2sigma"]["samples"], 101);
}

TEST(EstimationStatisticsTest, MuStepIsFollowedWhenEightyPercentOfItIsCovered) {
  EstimationStatistics s;
  int t = 0;
  double est = 0.9;
  for (; t < 50; ++t) s.observe(kDt * t, false, slips(est, 0.9 + 0.001 * std::sin(t), 0.8, 0.8));  // drift: no step
  for (int k = 1; k <= 5; ++k, ++t) s.observe(kDt * t, false, slips(est, 0.9 - 0.02 * k, 0.8, 0.8));  // 1 s ramp to 0.8
  for (; est > 0.8; ++t) {
    est -= 0.0051;  // the estimate follows at 0.0255/s
    s.observe(kDt * t, false, slips(est, 0.8, 0.8, 0.8));
  }
  ASSERT_EQ(s.mu_steps().size(), 1u);
  const auto& step = s.mu_steps()[0];
  EXPECT_NEAR(step.at_s, kDt * 49, 1e-12);
  EXPECT_NEAR(step.from, 0.9 + 0.001 * std::sin(49), 1e-12);
  EXPECT_NEAR(step.to, 0.8, 1e-12);
  // Followed once the error is within 20 % of the step (0.02): est <= 0.82 at the 16th update.
  EXPECT_NEAR(step.followed_after_s, kDt * (55 + 15 - 49), 1e-9);
}

TEST(EstimationStatisticsTest, AStepNeverFollowedIsReportedAsNull) {
  EstimationStatistics s;
  for (int t = 0; t < 10; ++t) s.observe(kDt * t, false, slips(0.9, t < 5 ? 0.9 : 0.7, 0.8, 0.8));
  ASSERT_EQ(s.mu_steps().size(), 1u);
  EXPECT_TRUE(s.json()["mu_steps"][0]["followed_after_s"].is_null());
}

TEST(EstimatorEventsTest, EachArrivalCostResetOfTheEstimatorIsAnEventInEventsJsonl) {
  RunRecord record;
  RunRecorder recorder(record, 16);
  const std::vector<FaultSpec> no_faults;
  FaultJudge judge(no_faults, JudgeTiming{});
  VehicleObservation vehicle;
  recorder.vehicle_notices(vehicle, 1.0, judge);
  vehicle.est_prior_resets = 1;
  recorder.vehicle_notices(vehicle, 1.05, judge);
  recorder.vehicle_notices(vehicle, 1.10, judge);  // the same count: no second event
  vehicle.est_prior_resets = 3;
  recorder.vehicle_notices(vehicle, 2.5, judge);
  ASSERT_EQ(record.estimator_events.size(), 2u);

  const auto path = std::filesystem::temp_directory_path() / ("hitch_estimator_events_" + std::to_string(::getpid()) + ".jsonl");
  const FaultInjector injector(no_faults);
  ASSERT_TRUE(write_events_jsonl(path.string(), {}, injector, {}, record.estimator_events));
  std::ifstream in(path);
  std::string line;
  std::vector<nlohmann::json> lines;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  std::filesystem::remove(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["source"], "estimator");
  EXPECT_EQ(lines[0]["event"], "prior_reset");
  EXPECT_DOUBLE_EQ(lines[0]["t_s"].get<double>(), 1.05);
  EXPECT_EQ(lines[0]["prior_resets"], 1);
  EXPECT_DOUBLE_EQ(lines[1]["t_s"].get<double>(), 2.5);
  EXPECT_EQ(lines[1]["prior_resets"], 3);
}

}  // namespace estimation_statistics_local
}  // namespace hitch::hil
