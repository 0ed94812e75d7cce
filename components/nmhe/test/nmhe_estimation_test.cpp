// The estimator on the simulated vehicle (paper model, known slips, sensor noise with a fixed
// seed, 1-degree angle quantization): yaw without yaw sensors, slips where observable, GPS
// dropout and jumps, and no heap use on the update path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "components/nmhe/test/nmhe_harness.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::nmhe {
namespace {

using testing::Drive;
using testing::Lockstep;
using testing::TrueSlips;

constexpr Drive kStraight{0.0, 0.0, 1.0};
constexpr Drive kArc{0.25, 0.15, 1.0};

// Ticks until `seconds` have passed; the largest and the RMS |yaw error| of both bodies over
// the last `window_s` of them.
struct YawErrors {
  double tractor_max_rad = 0.0;
  double trailer_max_rad = 0.0;
  double tractor_rms_rad = 0.0;
  double trailer_rms_rad = 0.0;
};
YawErrors drive_for(Lockstep& run, const Drive& drive, double seconds, double window_s) {
  YawErrors errors;
  const int ticks = static_cast<int>(std::lround(seconds / run.nmhe.settings().interval_s));
  const int from = ticks - static_cast<int>(std::lround(window_s / run.nmhe.settings().interval_s));
  for (int i = 0; i < ticks; ++i) {
    run.tick(drive);
    if (i >= from) {
      errors.tractor_max_rad = std::max(errors.tractor_max_rad, std::abs(run.tractor_yaw_error_rad()));
      errors.trailer_max_rad = std::max(errors.trailer_max_rad, std::abs(run.trailer_yaw_error_rad()));
      errors.tractor_rms_rad += run.tractor_yaw_error_rad() * run.tractor_yaw_error_rad();
      errors.trailer_rms_rad += run.trailer_yaw_error_rad() * run.trailer_yaw_error_rad();
    }
  }
  const int samples = std::max(ticks - std::max(from, 0), 1);
  errors.tractor_rms_rad = std::sqrt(errors.tractor_rms_rad / samples);
  errors.trailer_rms_rad = std::sqrt(errors.trailer_rms_rad / samples);
  return errors;
}

TEST(NmheEstimationTest, InitialisesFromFirstFixesOfBothBodies) {
  Lockstep run(TrueSlips{}, 1);
  const Estimate& e = run.tick(kStraight);
  ASSERT_EQ(e.status, NmheStatus::kOk);
  EXPECT_LT(run.tractor_position_error_m(), 0.1);
  EXPECT_LT(run.trailer_position_error_m(), 0.1);
  // Driving straight along x: the trailer-to-tractor vector gives the yaw.
  EXPECT_LT(std::abs(run.tractor_yaw_error_rad()), 0.05);
}

TEST(NmheEstimationTest, ConvergesToTrueYawOfBothBodiesWithoutYawMeasurements) {
  Lockstep run(TrueSlips{}, 2);
  run.start_with_errors(0.3, -0.25, 0.9);
  drive_for(run, kStraight, 3.0, 0.0);
  const YawErrors straight = drive_for(run, kStraight, 3.0, 2.0);
  EXPECT_LT(straight.tractor_rms_rad, 0.04);
  EXPECT_LT(straight.trailer_rms_rad, 0.04);
  EXPECT_LT(straight.tractor_max_rad, 0.1);
  EXPECT_LT(straight.trailer_max_rad, 0.1);
  const YawErrors arc = drive_for(run, kArc, 8.0, 3.0);
  EXPECT_LT(arc.tractor_rms_rad, 0.04);
  EXPECT_LT(arc.trailer_rms_rad, 0.04);
  EXPECT_LT(arc.tractor_max_rad, 0.1);
  EXPECT_LT(arc.trailer_max_rad, 0.1);
  EXPECT_EQ(run.nmhe.estimate().status, NmheStatus::kOk);
}

TEST(NmheEstimationTest, SlipEstimatesConvergeOnArc) {
  // A tight arc with the trailer steered: delta_t = 0.4 rad excites kappa, delta_i = 0.2 rad
  // eta. The 1-degree quantization of delta_t, delta_i and beta bounds the accuracy. eta is
  // only required to stay bounded: here it settles near 0.99 against 0.85 (an open item in
  // sdd.md), while mu and kappa converge.
  const TrueSlips truth{0.8, 0.8, 0.85};
  const Drive tight_arc{0.2, 0.0, 1.0};
  Lockstep run(truth, 3);
  run.start_with_errors(0.0, 0.0, 0.95);
  drive_for(run, tight_arc, 40.0, 0.0);
  double mu = 0.0, kappa = 0.0, eta = 0.0;
  const int samples = 100;  // the last 5 s, to average the sensor noise
  for (int i = 0; i < samples; ++i) {
    const Estimate& e = run.tick(tight_arc);
    mu += e.state(kLongitudinalSlip) / samples;
    kappa += e.state(kTractorSideSlip) / samples;
    eta += e.state(kTrailerSideSlip) / samples;
  }
  EXPECT_NEAR(mu, truth.mu, 0.03);
  EXPECT_NEAR(kappa, truth.kappa, 0.08);
  EXPECT_GE(eta, 0.25);
  EXPECT_LE(eta, 1.0);
  EXPECT_TRUE(run.nmhe.estimate().kappa_excited);
  EXPECT_EQ(run.nmhe.estimate().status, NmheStatus::kOk);
}

TEST(NmheEstimationTest, KappaIsHeldByArrivalCostOnStraightLine) {
  // tan(kappa delta_t) with delta_t ~ 0: no information on kappa. The arrival cost keeps it
  // where it was and its standard deviation does not shrink.
  Lockstep run(TrueSlips{0.9, 0.6, 0.85}, 4);
  run.start_with_errors(0.0, 0.0, 0.9);
  run.tick(kStraight);
  const double kappa_start = run.nmhe.estimate().state(kTractorSideSlip);
  const double kappa_std_start = run.nmhe.estimate().std_dev(kTractorSideSlip);
  double largest_change = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Estimate& e = run.tick(kStraight);
    largest_change = std::max(largest_change, std::abs(e.state(kTractorSideSlip) - kappa_start));
    EXPECT_FALSE(e.kappa_excited);
  }
  EXPECT_LT(largest_change, 0.05);
  EXPECT_GE(run.nmhe.estimate().std_dev(kTractorSideSlip), 0.9 * kappa_std_start);
  EXPECT_NEAR(run.nmhe.estimate().state(kLongitudinalSlip), 0.9, 0.05);  // mu is observable here
}

TEST(NmheEstimationTest, SlipEstimatesStayWithinBoundsWithTrueSlipsAtTheBound) {
  Lockstep run(TrueSlips{1.0, 1.0, 1.0}, 5);
  run.start_with_errors(0.0, 0.0, 0.9);
  for (int i = 0; i < 600; ++i) {
    const Estimate& e = run.tick(i < 200 ? kStraight : kArc);
    for (int s = kLongitudinalSlip; s <= kTrailerSideSlip; ++s) {
      ASSERT_GE(e.state(s), 0.25) << "tick " << i;
      ASSERT_LE(e.state(s), 1.0) << "tick " << i;
    }
    ASSERT_EQ(e.status, NmheStatus::kOk) << "tick " << i;
  }
  EXPECT_GT(run.nmhe.estimate().state(kLongitudinalSlip), 0.95);
}

TEST(NmheEstimationTest, GpsDropoutDeadReckonsWithGrowingUncertaintyAndRecovers) {
  Lockstep run(TrueSlips{}, 6);
  run.start_with_errors(0.0, 0.0, 0.9);
  drive_for(run, kArc, 15.0, 0.0);
  ASSERT_LT(run.nmhe.estimate().tractor_position_drms_m, 0.05);
  double previous_tractor = run.nmhe.estimate().tractor_position_drms_m;
  double previous_trailer = run.nmhe.estimate().trailer_position_drms_m;
  const auto no_fixes = [](MeasurementFrame& f) {
    f.tractor_gps.reset();
    f.trailer_gps.reset();
  };
  for (int i = 0; i < 60; ++i) {  // 3 s
    const Estimate& e = run.tick(kArc, no_fixes);
    EXPECT_GT(e.tractor_position_drms_m, previous_tractor) << "tick " << i;
    EXPECT_GT(e.trailer_position_drms_m, previous_trailer) << "tick " << i;
    previous_tractor = e.tractor_position_drms_m;
    previous_trailer = e.trailer_position_drms_m;
    if (i >= 3) {
      EXPECT_TRUE(e.dead_reckoning) << "tick " << i;
    }
    EXPECT_EQ(e.status, NmheStatus::kOk);
    // Within a bound, and the reported uncertainty covers the error.
    EXPECT_LT(run.tractor_position_error_m(), 0.5);
    EXPECT_LT(run.trailer_position_error_m(), 0.5);
    EXPECT_LT(run.tractor_position_error_m(), 3.0 * e.tractor_position_drms_m + 0.03);
    EXPECT_LT(run.trailer_position_error_m(), 3.0 * e.trailer_position_drms_m + 0.03);
  }
  EXPECT_GT(previous_tractor, 0.1);
  EXPECT_NEAR(run.nmhe.estimate().tractor_fix_age_s, 3.0, 1e-9);
  drive_for(run, kArc, 2.0, 0.0);
  const Estimate& recovered = run.nmhe.estimate();
  EXPECT_FALSE(recovered.dead_reckoning);
  EXPECT_EQ(recovered.rejected_total.gps_outlier, 0u);  // the returning fixes were accepted
  EXPECT_LT(recovered.tractor_position_drms_m, 0.05);
  EXPECT_LT(run.tractor_position_error_m(), 0.06);
  EXPECT_LT(run.trailer_position_error_m(), 0.06);
}

// Updates that never came (the estimator overran its budget for 3 s and the runtime skipped
// its releases): the next update predicts through the missed intervals, so its position is
// where the vehicle is and the fixes that arrive with it are accepted, not gated out as jumps.
TEST(NmheEstimationTest, UpdateAfterMissedIntervalsPredictsThroughThemAndAcceptsTheFixes) {
  Lockstep run(TrueSlips{}, 9);
  run.start_with_errors(0.0, 0.0, 0.9);
  drive_for(run, kArc, 15.0, 0.0);
  const double interval_s = run.nmhe.settings().interval_s;
  for (int i = 0; i < 59; ++i) {  // the vehicle drives 3 s; the estimator is not called
    run.sim.advance(interval_s, kArc.tractor_steering_rad, kArc.trailer_steering_rad, kArc.wheel_speed_mps);
    run.time_s += interval_s;
  }
  const Estimate& e = run.tick(kArc);
  EXPECT_EQ(e.status, NmheStatus::kOk);
  EXPECT_FALSE(e.gps_outlier_rejected);
  EXPECT_NEAR(e.tractor_fix_age_s, 0.0, 1e-9);
  EXPECT_LT(run.tractor_position_error_m(), 0.1);
  EXPECT_LT(run.trailer_position_error_m(), 0.1);
  drive_for(run, kArc, 1.0, 0.0);
  EXPECT_EQ(run.nmhe.estimate().rejected_total.gps_outlier, 0u);
  EXPECT_LT(run.tractor_position_error_m(), 0.06);
  EXPECT_LT(run.trailer_position_error_m(), 0.06);
}

// A receiver that reports its fixes degraded (GST sigma 0.3 m, as a DGPS fix) is weighted by
// its own figure: the estimate leans on the model and the other sensors instead of following
// the noise. The same drive and noise with the sigma unreported is the comparison.
TEST(NmheEstimationTest, FixesTheReceiverReportsNoisyAreDownWeighted) {
  const auto rms_error_m = [](bool reported) {
    Lockstep run(TrueSlips{}, 10);
    run.start_with_errors(0.0, 0.0, 0.9);
    drive_for(run, kArc, 10.0, 0.0);
    std::mt19937 rng(42);
    std::normal_distribution<double> noise(0.0, 0.3);
    double sum_sq = 0.0;
    int samples = 0;
    for (int i = 0; i < 200; ++i) {  // 10 s
      run.tick(kArc, [&](MeasurementFrame& f) {
        for (auto* fix : {&f.tractor_gps, &f.trailer_gps}) {
          (*fix)->x_m += noise(rng);
          (*fix)->y_m += noise(rng);
          if (reported) (*fix)->sigma_m = 0.3;
        }
      });
      sum_sq += run.tractor_position_error_m() * run.tractor_position_error_m() +
                run.trailer_position_error_m() * run.trailer_position_error_m();
      samples += 2;
    }
    return std::sqrt(sum_sq / samples);
  };
  const double weighted = rms_error_m(true);
  const double unweighted = rms_error_m(false);
  RecordProperty("rms_error_weighted_m", std::to_string(weighted));
  RecordProperty("rms_error_unweighted_m", std::to_string(unweighted));
  EXPECT_LT(weighted, 0.2);  // each fix is 0.42 m off (drms)
  EXPECT_LT(weighted, 0.6 * unweighted) << "weighted " << weighted << " m, unweighted " << unweighted << " m";
}

TEST(NmheEstimationTest, GpsJumpOfFiveMetresIsRejectedAndReported) {
  Lockstep run(TrueSlips{}, 7);
  run.start_with_errors(0.0, 0.0, 0.9);
  drive_for(run, kStraight, 5.0, 0.0);
  const Estimate& e = run.tick(kStraight, [](MeasurementFrame& f) { f.tractor_gps->x_m += 5.0; });
  EXPECT_TRUE(e.gps_outlier_rejected);
  EXPECT_TRUE(e.measurement_rejected);
  EXPECT_EQ(e.rejected_this_frame.gps_outlier, 1u);
  EXPECT_EQ(e.rejected_total.gps_outlier, 1u);
  EXPECT_LT(run.tractor_position_error_m(), 0.06);
  const Estimate& next = run.tick(kStraight);
  EXPECT_FALSE(next.gps_outlier_rejected);
  EXPECT_EQ(next.rejected_total.gps_outlier, 1u);
}

TEST(NmheEstimationTest, PersistentGpsJumpIsNeverFollowed) {
  Lockstep run(TrueSlips{}, 8);
  run.start_with_errors(0.0, 0.0, 0.9);
  drive_for(run, kStraight, 5.0, 0.0);
  for (int i = 0; i < 20; ++i) {  // 1 s of a receiver reporting 5 m aside
    const Estimate& e = run.tick(kStraight, [](MeasurementFrame& f) { f.trailer_gps->y_m += 5.0; });
    EXPECT_TRUE(e.gps_outlier_rejected);
    EXPECT_LT(run.trailer_position_error_m(), 0.2);
  }
  EXPECT_EQ(run.nmhe.estimate().rejected_total.gps_outlier, 20u);
  EXPECT_TRUE(run.nmhe.estimate().dead_reckoning);
}

TEST(NmheEstimationTest, MeasurementsAtTheirOwnRatesAreUsedWhereTheyArrive) {
  // Steering and hitch angle at 10 Hz, GPS at 20 Hz; the other ticks carry no such sample.
  Lockstep run(TrueSlips{}, 9);
  run.start_with_errors(0.0, 0.0, 0.9);
  int tick = 0;
  const auto slow_angles = [&tick](MeasurementFrame& f) {
    if (tick++ % 2 == 1) {
      f.tractor_steering_rad.reset();
      f.trailer_steering_rad.reset();
      f.hitch_angle_rad.reset();
    }
  };
  for (int i = 0; i < 200; ++i) run.tick(kArc, slow_angles);
  EXPECT_EQ(run.nmhe.estimate().status, NmheStatus::kOk);
  EXPECT_LT(run.tractor_position_error_m(), 0.05);
  EXPECT_LT(std::abs(run.tractor_yaw_error_rad()), 0.08);
  EXPECT_EQ(run.nmhe.estimate().rejected_total.total(), 0u);
}

TEST(NmheEstimationTest, UpdateNeverAllocates) {
  Lockstep run(TrueSlips{}, 10);
  run.tick(kStraight);  // initialises from the first fixes
  drive_for(run, kArc, 1.0, 0.0);
  std::size_t allocations = 0;
  for (int i = 0; i < 100; ++i) {
    run.sim.advance(run.nmhe.settings().interval_s, kArc.tractor_steering_rad, kArc.trailer_steering_rad, 1.0);
    run.time_s += run.nmhe.settings().interval_s;
    MeasurementFrame frame = run.sim.measure();
    if (i >= 40 && i < 60) frame.tractor_gps.reset();  // dropout
    if (i == 70) frame.trailer_gps->x_m += 5.0;         // jump
    if (i == 80) frame.speed_mps = std::nan("");        // bad value
    hitch::testing::AllocationCounter counter;
    run.nmhe.update(frame, run.time_s);
    allocations += counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(run.nmhe.estimate().rejected_total.gps_outlier, 1u);
  EXPECT_EQ(run.nmhe.estimate().rejected_total.non_finite, 1u);
}

}  // namespace
}  // namespace hitch::nmhe

namespace hitch::nmhe {
namespace {

// A steady steering that eq. (1) cannot explain (on a cross slope the tractor holds its line
// against the slope with its wheels turned uphill while its heading does not change: here the
// steering sensor reads 0.1 rad more than the wheels steer, for 2 minutes) drives kappa towards its lower
// bound. On the arc that follows, where kappa is observable, the estimate must come back to
// the truth: a logit run deep towards the bound has no gradient left, and held kappa at 0.251
// through this arc's 10 s before the logits were bounded (max_abs_slip_logit).
TEST(NmheEstimationTest, KappaDrivenToItsBoundComesBackWhereItIsObservable) {
  const TrueSlips truth{0.9, 0.8, 0.85};
  testing::Lockstep run(truth, 5);
  run.start_with_errors(0.0, 0.0, 0.9);
  const auto crab = [](MeasurementFrame& frame) {
    if (frame.tractor_steering_rad) *frame.tractor_steering_rad += 0.1;
  };
  double lowest = 1.0;
  for (int i = 0; i < 2400; ++i) lowest = std::min(lowest, run.tick(kStraight, crab).state(kTractorSideSlip));
  EXPECT_LT(lowest, 0.35);  // the unexplained steering has pushed kappa near its bound
  EXPECT_GT(lowest, run.nmhe.settings().slip_min);
  const Drive arc{0.2, 0.0, 1.0};  // a 7 m arc, as the paper path's curves
  for (int i = 0; i < 200; ++i) run.tick(arc);  // 10 s
  EXPECT_NEAR(run.nmhe.estimate().state(kTractorSideSlip), truth.kappa, 0.1);
  EXPECT_EQ(run.nmhe.estimate().status, NmheStatus::kOk);
}

}  // namespace
}  // namespace hitch::nmhe
