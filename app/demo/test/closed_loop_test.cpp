#include "app/demo/closed_loop.hpp"

#include <gtest/gtest.h>

#include "contracts/path/paper_path.hpp"

namespace hitch::demo {
namespace {

// Advances 1 us per reading: each timed solve (two readings) lasts exactly 1 us.
class SteppingClock final : public ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override { return now_ += 1000; }

 private:
  mutable std::int64_t now_ = 0;
};

DemoResult run(control_stack::ControllerSetKind kind, reference::ReferenceMode mode) {
  DemoOptions options;
  options.controller = kind;
  options.reference = mode;
  return run_demo(reference::paper_path(), options, SteppingClock{});
}

// The paper path's accuracy targets (straights 2 cm, curves 10 cm, mean) hold on the nominal model.
TEST(ClosedLoopTest, CooperativePreviewMeetsTheAccuracyTargetsOnThePaperPath) {
  const DemoResult result = run(control_stack::ControllerSetKind::kCooperative, reference::ReferenceMode::kPreview);
  ASSERT_TRUE(result.completed) << result.error;
  EXPECT_EQ(result.failed_samples, 0);
  EXPECT_LT(result.tractor.straight.mean_m, 0.02);
  EXPECT_LT(result.trailer.straight.mean_m, 0.02);
  EXPECT_LT(result.tractor.curve.mean_m, 0.10);
  EXPECT_LT(result.trailer.curve.mean_m, 0.10);
  EXPECT_GT(result.tractor.curve.samples, 0);
  EXPECT_GT(result.tractor.straight.samples, 0);
  EXPECT_EQ(result.tractor.all.samples, result.tractor.straight.samples + result.tractor.curve.samples);
  // 152.8 m at mu v = 0.9 m/s from 2.4 m along: about 167 s, 835 samples.
  EXPECT_NEAR(result.sim_time_s, (reference::paper_path().length_m() - 2.4) / 0.9, 3.0);
}

TEST(ClosedLoopTest, EveryControllerOfTheSetIsTimedBySample) {
  const DemoResult result = run(control_stack::ControllerSetKind::kCooperative, reference::ReferenceMode::kPreview);
  ASSERT_EQ(result.controllers.size(), 2u);
  EXPECT_EQ(result.controllers[0].name, "tractor");
  EXPECT_EQ(result.controllers[1].name, "trailer");
  for (const ControllerReport& report : result.controllers) {
    EXPECT_EQ(report.solve_time.samples, result.samples);
    EXPECT_EQ(report.solve_time.median_us, 1.0);
    EXPECT_EQ(report.solve_time.max_us, 1.0);
  }
}

TEST(ClosedLoopTest, CentralizedControllerCompletesThePath) {
  const DemoResult result = run(control_stack::ControllerSetKind::kCentralized, reference::ReferenceMode::kPreview);
  ASSERT_TRUE(result.completed) << result.error;
  EXPECT_EQ(result.failed_samples, 0);
  ASSERT_EQ(result.controllers.size(), 1u);
  EXPECT_LT(result.tractor.straight.mean_m, 0.05);
}

TEST(ClosedLoopTest, DecentralizedControllersCompleteThePath) {
  const DemoResult result = run(control_stack::ControllerSetKind::kDecentralized, reference::ReferenceMode::kPreview);
  ASSERT_TRUE(result.completed) << result.error;
  EXPECT_EQ(result.failed_samples, 0);
  EXPECT_LT(result.tractor.straight.mean_m, 0.10);
}

// The paper's look-ahead target leaves a steady error on curves by construction (section 4.4),
// larger than the preview's.
TEST(ClosedLoopTest, LookaheadReferenceCompletesWithALargerCurveError) {
  const DemoResult lookahead = run(control_stack::ControllerSetKind::kCooperative, reference::ReferenceMode::kLookahead);
  ASSERT_TRUE(lookahead.completed) << lookahead.error;
  const DemoResult preview = run(control_stack::ControllerSetKind::kCooperative, reference::ReferenceMode::kPreview);
  EXPECT_GT(lookahead.tractor.curve.mean_m, preview.tractor.curve.mean_m);
}

TEST(ClosedLoopTest, NonPositiveSpeedIsRefused) {
  DemoOptions options;
  options.speed_mps = 0.0;
  const DemoResult result = run_demo(reference::paper_path(), options, SteppingClock{});
  EXPECT_FALSE(result.completed);
  EXPECT_EQ(result.samples, 0);
  EXPECT_FALSE(result.error.empty());
}

}  // namespace
}  // namespace hitch::demo
