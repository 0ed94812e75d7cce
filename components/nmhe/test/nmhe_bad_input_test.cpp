// Bad input never reaches the estimate: non-finite and out-of-range measurements, bad frame
// times, bad settings, an arrival cost that is not positive definite; and the statuses that
// report a degraded estimate.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "components/nmhe/measurement_screen.hpp"
#include "components/nmhe/test/nmhe_harness.hpp"

namespace hitch::nmhe {
namespace {

using testing::Drive;
using testing::kDeg;
using testing::Lockstep;
using testing::make_estimator;
using testing::TrueSlips;

constexpr Drive kStraightDrive{0.0, 0.0, 1.0};
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void converge(Lockstep& run) {
  run.start_with_errors(0.0, 0.0, 0.9);
  for (int i = 0; i < 60; ++i) run.tick(kStraightDrive);
}

TEST(NmheBadInputTest, NonFiniteMeasurementOfEveryChannelIsRejectedAndCounted) {
  Lockstep run(TrueSlips{}, 21);
  converge(run);
  const Estimate& e = run.tick(kStraightDrive, [](MeasurementFrame& f) {
    f.tractor_gps->x_m = kNan;
    f.trailer_gps->y_m = kInf;
    f.speed_mps = kNan;
    f.tractor_steering_rad = -kInf;
    f.trailer_steering_rad = kNan;
    f.hitch_angle_rad = kNan;
  });
  EXPECT_EQ(e.rejected_this_frame.non_finite, 6u);
  EXPECT_EQ(e.rejected_total.non_finite, 6u);
  EXPECT_TRUE(e.measurement_rejected);
  EXPECT_EQ(e.status, NmheStatus::kOk);
  EXPECT_TRUE(e.state.allFinite());
  EXPECT_TRUE(e.std_dev.allFinite());
  EXPECT_NEAR(e.tractor_fix_age_s, run.nmhe.settings().interval_s, 1e-9);  // the fix was not used
  EXPECT_LT(run.tractor_position_error_m(), 0.06);
}

TEST(NmheBadInputTest, OutOfRangeMeasurementsAreRejectedAndCounted) {
  Lockstep run(TrueSlips{}, 22);
  converge(run);
  const Estimate& e = run.tick(kStraightDrive, [](MeasurementFrame& f) {
    f.tractor_gps->x_m = 1e7;
    f.speed_mps = 50.0;
    f.tractor_steering_rad = 60.0 * kDeg;
    f.trailer_steering_rad = -45.0 * kDeg;
    f.hitch_angle_rad = 120.0 * kDeg;
  });
  EXPECT_EQ(e.rejected_this_frame.out_of_range, 5u);
  EXPECT_EQ(e.rejected_this_frame.non_finite, 0u);
  EXPECT_NE(e.speed_mps, 50.0);
  EXPECT_LT(std::abs(e.tractor_steering_rad), 0.1);
  EXPECT_LT(run.tractor_position_error_m(), 0.06);
  EXPECT_EQ(e.status, NmheStatus::kOk);
}

TEST(NmheBadInputTest, ScreenKeepsValidChannelsAndDropsOnlyTheBadOne) {
  MeasurementFrame frame;
  frame.tractor_gps = PlanarFix{1.0, 2.0};
  frame.speed_mps = kNan;
  frame.hitch_angle_rad = 0.1;
  RejectionCounts counts;
  const MeasurementFrame screened = screen_measurements(frame, NmheSettings{}, counts);
  ASSERT_TRUE(screened.tractor_gps.has_value());
  EXPECT_EQ(screened.tractor_gps->y_m, 2.0);
  EXPECT_FALSE(screened.speed_mps.has_value());
  EXPECT_EQ(screened.hitch_angle_rad, 0.1);
  EXPECT_EQ(counts.non_finite, 1u);
  EXPECT_EQ(counts.total(), 1u);
}

TEST(NmheBadInputTest, FrameWithTimeNotAfterTheLastIsRejected) {
  Lockstep run(TrueSlips{}, 23);
  converge(run);
  const NmheVector before = run.nmhe.estimate().state;
  const Estimate& same = run.nmhe.update(run.sim.measure(), run.time_s);
  EXPECT_EQ(same.status, NmheStatus::kRejectedFrame);
  EXPECT_EQ(same.rejected_this_frame.bad_time, 1u);
  EXPECT_EQ(same.state, before);
  const Estimate& nan_time = run.nmhe.update(run.sim.measure(), kNan);
  EXPECT_EQ(nan_time.status, NmheStatus::kRejectedFrame);
  EXPECT_EQ(nan_time.rejected_total.bad_time, 2u);
  EXPECT_EQ(run.tick(kStraightDrive).status, NmheStatus::kOk);
}

TEST(NmheBadInputTest, WaitsForValidFixesOfBothBodiesBeforeEstimating) {
  const auto owned = make_estimator();
  MovingHorizonEstimator& nmhe = *owned;
  MeasurementFrame frame;
  frame.tractor_gps = PlanarFix{1.0, 0.0};
  frame.trailer_gps = PlanarFix{kNan, 0.0};
  EXPECT_EQ(nmhe.update(frame, 0.05).status, NmheStatus::kInitializing);
  EXPECT_EQ(nmhe.estimate().rejected_total.non_finite, 1u);
  frame.trailer_gps = PlanarFix{-1.6, 0.0};
  EXPECT_EQ(nmhe.update(frame, 0.10).status, NmheStatus::kOk);
  EXPECT_NEAR(nmhe.estimate().state(kTractorYaw), 0.0, 1e-12);
  EXPECT_NEAR(nmhe.estimate().state(kLongitudinalSlip), 0.9, 1e-9);
}

TEST(NmheBadInputTest, InitializeRefusesNonFiniteOrNonPositiveInput) {
  const auto owned = make_estimator();
  MovingHorizonEstimator& nmhe = *owned;
  NmheVector x = NmheVector::Constant(0.5);
  NmheVector std_dev = NmheVector::Constant(0.1);
  x(kTractorYaw) = kNan;
  EXPECT_FALSE(nmhe.initialize(x, std_dev, 0.0));
  x(kTractorYaw) = 0.0;
  std_dev(kTrailerYaw) = 0.0;
  EXPECT_FALSE(nmhe.initialize(x, std_dev, 0.0));
  EXPECT_FALSE(nmhe.initialized());
}

// Refused settings give no estimator and an error naming the bad setting.
TEST(NmheBadInputTest, InvalidSettingsAreRefusedAtCreateNamingTheSetting) {
  NmheSettings settings;
  settings.horizon = 1;
  EXPECT_FALSE(validate(settings).empty());
  std::string error;
  EXPECT_EQ(MovingHorizonEstimator::create(settings, model::VehicleGeometry{}, error), nullptr);
  EXPECT_NE(error.find("horizon"), std::string::npos) << error;
  settings = NmheSettings{};
  settings.interval_s = 0.0;
  error.clear();
  EXPECT_EQ(MovingHorizonEstimator::create(settings, model::VehicleGeometry{}, error), nullptr);
  EXPECT_NE(error.find("interval_s"), std::string::npos) << error;
  settings = NmheSettings{};
  settings.slip_min = 2.0;
  error.clear();
  EXPECT_EQ(MovingHorizonEstimator::create(settings, model::VehicleGeometry{}, error), nullptr);
  EXPECT_NE(error.find("slip_min"), std::string::npos) << error;
  error = "stale";
  EXPECT_NE(MovingHorizonEstimator::create(NmheSettings{}, model::VehicleGeometry{}, error), nullptr);
  EXPECT_TRUE(error.empty()) << error;
  settings = NmheSettings{};
  settings.gps_std_m = -1.0;
  EXPECT_FALSE(validate(settings).empty());
  settings = NmheSettings{};
  settings.initial_slip = 1.0;  // on the bound: no logit
  EXPECT_FALSE(validate(settings).empty());
  EXPECT_TRUE(validate(NmheSettings{}).empty());
}

TEST(NmheBadInputTest, EstimateOutsideItsBoundsIsReported) {
  // Started with the trailer 10 m from the tractor and no fixes to correct it.
  Lockstep run(TrueSlips{}, 24);
  NmheVector x;
  x << run.sim.state(), 0.9, 0.9, 0.9;
  x(kTrailerX) -= 10.0;
  NmheVector std_dev = NmheVector::Constant(0.05);
  ASSERT_TRUE(run.nmhe.initialize(x, std_dev, 0.0));
  EXPECT_EQ(run.nmhe.estimate().status, NmheStatus::kBoundViolation);
  const Estimate& e = run.tick(kStraightDrive, [](MeasurementFrame& f) { f.trailer_gps.reset(); });
  EXPECT_EQ(e.status, NmheStatus::kBoundViolation);
}

TEST(NmheBadInputTest, LargeStepsForSeveralTicksAreReportedAsNotConverging) {
  NmheSettings settings;
  settings.divergence_step = 1e-9;  // every step counts as large
  settings.divergence_ticks = 3;
  Lockstep run(TrueSlips{}, 25, settings);
  run.start_with_errors(0.0, 0.0, 0.9);
  EXPECT_EQ(run.tick(kStraightDrive).status, NmheStatus::kOk);
  EXPECT_EQ(run.tick(kStraightDrive).status, NmheStatus::kOk);
  EXPECT_EQ(run.tick(kStraightDrive).status, NmheStatus::kNotConverging);
}

TEST(NmheBadInputTest, APriorCovarianceThatIsNotPositiveDefiniteInFloatingPointIsResetWithAnEvent) {
  // A variance 1e-24 beside ones of 1e-2: positive in exact arithmetic, but below the round-off
  // of the largest, so its inverse would be noise. The arrival cost restarts instead.
  Lockstep run(TrueSlips{}, 26);
  NmheVector x;
  x << run.sim.state(), 0.9, 0.9, 0.9;
  NmheVector std_dev = NmheVector::Constant(0.1);
  std_dev(kTractorYaw) = 1e-12;
  ASSERT_TRUE(run.nmhe.initialize(x, std_dev, 0.0));  // the window's first arrival cost
  EXPECT_TRUE(run.nmhe.estimate().prior_reset);
  EXPECT_EQ(run.nmhe.estimate().prior_resets, 1u);
  // The reset prior is the start covariance, well conditioned: the next ticks keep theirs.
  for (int i = 0; i < 5; ++i) {
    const Estimate& e = run.tick(kStraightDrive);
    EXPECT_FALSE(e.prior_reset);
    EXPECT_EQ(e.prior_resets, 1u);
    EXPECT_EQ(e.status, NmheStatus::kOk);
    EXPECT_TRUE(e.state.allFinite());
    EXPECT_TRUE(e.covariance.allFinite());
  }
}

// A restart from a full covariance that cannot be an arrival cost: the window starts from the
// start covariance instead, the estimate says so (prior_reset, counted: the HIL writes it to
// events.jsonl), and every later estimate and steering estimate is finite with status ok.
void expect_reset_and_finite_estimates(const NmheMatrix& covariance, unsigned seed) {
  Lockstep run(TrueSlips{}, seed);
  NmheVector x;
  x << run.sim.state(), 0.9, 0.9, 0.9;
  ASSERT_TRUE(run.nmhe.initialize(x, covariance, 0.0));
  EXPECT_TRUE(run.nmhe.estimate().prior_reset);
  EXPECT_EQ(run.nmhe.estimate().prior_resets, 1u);
  EXPECT_TRUE(run.nmhe.estimate().covariance.allFinite());  // the start covariance, not the bad one
  EXPECT_EQ(run.nmhe.estimate().status, NmheStatus::kOk);
  for (int i = 0; i < 40; ++i) {
    const Estimate& e = run.tick(kStraightDrive);
    ASSERT_EQ(e.status, NmheStatus::kOk) << "tick " << i;
    EXPECT_EQ(e.prior_resets, 1u);
    EXPECT_TRUE(e.state.allFinite());
    EXPECT_TRUE(e.covariance.allFinite());
    EXPECT_TRUE(std::isfinite(e.tractor_steering_rad) && std::isfinite(e.trailer_steering_rad));
  }
  EXPECT_LT(run.tractor_position_error_m(), 0.1);
}

NmheMatrix usable_covariance() {
  NmheVector std_dev;
  std_dev << 0.03, 0.03, 0.1, 0.03, 0.03, 0.1, 0.05, 0.05, 0.05;
  return std_dev.cwiseProduct(std_dev).asDiagonal();
}

TEST(NmheBadInputTest, ARestartCovarianceThatIsNotSymmetricIsResetWithAnEvent) {
  NmheMatrix p = usable_covariance();
  p(kTractorYaw, kTractorSideSlip) = 0.004;  // its transpose entry stays 0
  expect_reset_and_finite_estimates(p, 41);
}

TEST(NmheBadInputTest, ARestartCovarianceWithANegativeEigenvalueIsResetWithAnEvent) {
  NmheMatrix p = usable_covariance();
  p(kTractorYaw, kTractorSideSlip) = p(kTractorSideSlip, kTractorYaw) = 0.01;  // |rho| > 1
  ASSERT_NE(Eigen::LLT<NmheMatrix>(p).info(), Eigen::Success);
  expect_reset_and_finite_estimates(p, 42);
}

TEST(NmheBadInputTest, NanInTheArrivalCostIsResetWithAnEvent) {
  for (const double bad : {kNan, kInf}) {
    NmheMatrix p = usable_covariance();
    p(kTrailerSideSlip, kTrailerSideSlip) = bad;
    expect_reset_and_finite_estimates(p, 43);
  }
}

TEST(NmheBadInputTest, AnArrivalCostThatWouldMakeTheKktSystemSingularIsResetWithAnEvent) {
  // A variance of 1e300 on kappa: its prior weight 1e-300 is round-off beside the others, and on
  // a straight line little else observes kappa (tan(kappa delta_t) at delta_t near 0): the KKT
  // system would be singular to working precision.
  NmheMatrix p = usable_covariance();
  p(kTractorSideSlip, kTractorSideSlip) = 1e300;
  expect_reset_and_finite_estimates(p, 44);
}

TEST(NmheBadInputTest, AUsableRestartCovarianceIsKeptAndItsDeviationsReported) {
  Lockstep run(TrueSlips{}, 45);
  NmheVector x;
  x << run.sim.state(), 0.9, 0.9, 0.9;
  NmheMatrix p = usable_covariance();
  p(kTractorYaw, kTractorSideSlip) = p(kTractorSideSlip, kTractorYaw) = 0.002;  // correlated, SPD
  ASSERT_TRUE(run.nmhe.initialize(x, p, 0.0));
  const Estimate& e = run.nmhe.estimate();
  EXPECT_FALSE(e.prior_reset);
  EXPECT_EQ(e.prior_resets, 0u);
  EXPECT_LT(e.std_dev(kTractorSideSlip), 0.051);  // not the start deviation 0.2
  EXPECT_FALSE(run.nmhe.initialize(NmheVector::Constant(kNan), p, 1.0));
}

TEST(NmheBadInputTest, ReportedCovarianceIsSymmetricPositiveDefiniteAndMatchesTheStandardDeviations) {
  Lockstep run(TrueSlips{}, 27);
  converge(run);
  const Estimate& e = run.nmhe.estimate();
  ASSERT_EQ(e.status, NmheStatus::kOk);
  EXPECT_LT((e.covariance - e.covariance.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::LLT<NmheMatrix> llt(e.covariance);
  EXPECT_EQ(llt.info(), Eigen::Success);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(e.std_dev(i), std::sqrt(e.covariance(i, i)), 1e-15);
  // The yaw and the side slip are correlated through the model, and the reported matrix says so.
  EXPECT_GT(std::abs(e.covariance(kTractorYaw, kTractorSideSlip)), 0.0);
  EXPECT_EQ(e.prior_resets, 0u);
}

}  // namespace
}  // namespace hitch::nmhe
