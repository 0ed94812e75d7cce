// The stack in the closed loop on the nominal model (nominal_loop.hpp): the NMHE converges,
// the controllers track, and switching sets mid-run keeps tracking without allocating.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "components/control_stack/test/nominal_loop.hpp"
#include "contracts/path/paper_path.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::control_stack {
namespace {

using testing::NominalLoop;

double yaw_error_rad(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * 3.14159265358979323846)); }

struct Errors {
  double tractor_mean_m = 0.0;
  double trailer_mean_m = 0.0;
  double tractor_max_m = 0.0;
  double trailer_max_m = 0.0;
  double yaw_max_rad = 0.0;
  int samples = 0;
  void add(const NominalLoop& loop) {
    const double t = loop.tractor_error_m();
    const double i = loop.trailer_error_m();
    tractor_mean_m += (t - tractor_mean_m) / (samples + 1);
    trailer_mean_m += (i - trailer_mean_m) / (samples + 1);
    ++samples;
    tractor_max_m = std::max(tractor_max_m, t);
    trailer_max_m = std::max(trailer_max_m, i);
    const auto& x = loop.stack->estimate().pose;
    yaw_max_rad = std::max({yaw_max_rad, yaw_error_rad(x(2), loop.pose(2)), yaw_error_rad(x(5), loop.pose(5))});
  }
};

TEST(ControlStackLoopTest, NmheConvergesAndTheCooperativeSetTracksTheFirstStraight) {
  const auto path = reference::paper_path();
  NominalLoop loop(path, {});
  ASSERT_TRUE(loop.ready());
  ASSERT_EQ(loop.start(), nmhe::NmheStatus::kOk);
  Errors errors;
  while (loop.time_s() < 30.0) {
    loop.tick();
    if (loop.time_s() > 5.0) errors.add(loop);
  }
  EXPECT_LT(errors.tractor_mean_m, 0.02);
  EXPECT_LT(errors.trailer_mean_m, 0.02);
  EXPECT_LT(errors.tractor_max_m, 0.06);
  EXPECT_LT(errors.trailer_max_m, 0.06);
  EXPECT_LT(errors.yaw_max_rad, 0.03);
  const auto& e = loop.stack->estimator_estimate();
  EXPECT_EQ(e.status, nmhe::NmheStatus::kOk);
  EXPECT_NEAR(loop.stack->estimate().mu, 0.9, 0.03);  // mu is observable on a straight
  EXPECT_LT(e.tractor_position_drms_m, 0.03);
  EXPECT_EQ(e.rejected_total.total(), 0u);
}

TEST(ControlStackLoopTest, TracksTheFirstCurveWithinTenCentimetres) {
  const auto path = reference::paper_path();
  NominalLoop loop(path, {});
  ASSERT_EQ(loop.start(), nmhe::NmheStatus::kOk);
  Errors curve;
  while (loop.time_s() < 65.0) {
    loop.tick();
    const double s = path.closest(loop.pose(3), loop.pose(4)).point.s_m;
    if (s > 32.0 && s < 58.0 && path.closest(loop.pose(0), loop.pose(1)).point.kind == reference::SegmentKind::kCurve) {
      curve.add(loop);
    }
  }
  ASSERT_GT(curve.samples, 1000);
  EXPECT_LT(curve.tractor_mean_m, 0.10);
  EXPECT_LT(curve.trailer_mean_m, 0.10);
  EXPECT_LT(curve.yaw_max_rad, 0.05);
  // On the arc kappa is excited and learnt.
  EXPECT_TRUE(loop.stack->estimator_estimate().kappa_excited);
  EXPECT_NEAR(loop.stack->estimate().kappa, 0.85, 0.05);
}

TEST(ControlStackLoopTest, SwitchingSetsMidRunKeepsTrackingAndAllocatesNothing) {
  const auto path = reference::paper_path();
  NominalLoop loop(path, {});
  ASSERT_EQ(loop.start(), nmhe::NmheStatus::kOk);
  while (loop.time_s() < 8.0) loop.tick();
  const ControllerSetKind order[] = {ControllerSetKind::kCentralized, ControllerSetKind::kDecentralized,
                                     ControllerSetKind::kCooperative, ControllerSetKind::kDecentralized};
  Errors errors;
  ::hitch::testing::AllocationCounter counter;
  for (const auto kind : order) {
    ASSERT_EQ(loop.stack->select(kind), ocp::SolveStatus::kSuccess);
    const double until_s = loop.time_s() + 4.0;
    while (loop.time_s() < until_s) {
      loop.tick();
      errors.add(loop);
    }
    EXPECT_EQ(loop.stack->active_controller(), kind);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_LT(errors.tractor_max_m, 0.06);
  EXPECT_LT(errors.trailer_max_m, 0.06);
  EXPECT_LT(errors.tractor_mean_m, 0.02);
}

TEST(ControlStackLoopTest, OverrunsEveryOtherSampleStillTrack) {
  const auto path = reference::paper_path();
  NominalLoop loop(path, {});
  ASSERT_EQ(loop.start(), nmhe::NmheStatus::kOk);
  long samples = 0;
  Errors errors;
  while (loop.time_s() < 20.0) {
    loop.tick([&](ControlStack& s) {
      if (++samples % 2 == 0) {
        EXPECT_EQ(s.control_step_overrun(nullptr).source, SteeringSource::kShiftedPlan);
      } else {
        s.control_step(nullptr);
      }
    });
    if (loop.time_s() > 5.0) errors.add(loop);
  }
  EXPECT_LT(errors.tractor_mean_m, 0.03);
  EXPECT_LT(errors.trailer_mean_m, 0.03);
}

}  // namespace
}  // namespace hitch::control_stack
