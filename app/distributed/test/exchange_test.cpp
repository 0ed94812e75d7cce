// The two sides of the distributed cooperative set without DDS: their exchange rule against
// the single-process set, refused requests and plans, the fallback on a missing plan, and no
// allocation per sample.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/distributed/test/test_system.hpp"
#include "app/distributed/tractor_side.hpp"
#include "app/distributed/trailer_side.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::distributed {
namespace {

// The trailer answered in the same process, every sample: the exchange with zero transport.
class InProcessPair final : public SampleController {
 public:
  InProcessPair(TractorSide& tractor, TrailerSide& trailer) : tractor_(tractor), trailer_(trailer) {}
  int horizon() const noexcept override { return tractor_.horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override { tractor_.set_node(k, r, s); }
  void set_measured_steering(const nmpc::MeasuredSteering& m) noexcept override { tractor_.set_measured_steering(m); }
  void reset(const State& x0) noexcept override { tractor_.reset(x0); }
  SampleOutput step(std::uint32_t sample, const State& x0) noexcept override {
    trailer_.answer(tractor_.request(sample, x0, 0), reply_, nullptr);
    const TractorSolve own = tractor_.solve(sample, x0, nullptr);
    accepted_ = tractor_.accept(reply_);
    return {own.tractor_rad, tractor_.trailer_steering(sample), own.status};
  }
  bool accepted() const { return accepted_; }

 private:
  TractorSide& tractor_;
  TrailerSide& trailer_;
  hitch_msg_TrailerPlan reply_{};
  bool accepted_ = false;
};

struct Sides {
  std::unique_ptr<TractorSide> tractor;
  std::unique_ptr<TrailerSide> trailer;
};

Sides make_sides(const nmpc::NmpcConfig& config = {}) {
  std::string error;
  Sides sides{TractorSide::create(config, error), nullptr};
  EXPECT_TRUE(sides.tractor) << error;
  sides.trailer = TrailerSide::create(config, error);
  EXPECT_TRUE(sides.trailer) << error;
  return sides;
}

// A request with the paper's horizon taken from a tractor side that has seen one sample.
hitch_msg_TrailerRequest valid_request(TractorSide& tractor) {
  State x0 = State::Zero();
  x0(3) = -2.4;
  for (int k = 0; k <= tractor.horizon(); ++k) tractor.set_node(k, {0.2 * k, 0, 0, 0.2 * k - 2.4, 0, 0}, {});
  tractor.set_measured_steering({0.01, -0.02});
  tractor.reset(x0);
  return tractor.request(0, x0, 0);
}

TEST(DistributedExchangeTest, InProcessSidesSteerBitForBitLikeTheCooperativeSet) {
  const reference::Path path = reference::paper_path();
  const LoopOptions options;
  constexpr std::uint32_t kSamples = test::kComparedSamples;
  const auto expected = test::single_process_run(path, options, kSamples);
  ASSERT_EQ(expected.size(), kSamples);

  Sides sides = make_sides(options.nmpc);
  InProcessPair pair(*sides.tractor, *sides.trailer);
  std::string loop_error;
  const auto loop = PaperLoop::create(path, options, loop_error);
  ASSERT_TRUE(loop) << loop_error;
  std::vector<LoopSample> got;
  run_samples(*loop, pair, kSamples, 0, got);
  ASSERT_EQ(got.size(), kSamples);
  for (std::uint32_t j = 0; j < kSamples; ++j) {
    EXPECT_EQ(got[j].tractor_rad, expected[j].tractor_rad) << "sample " << j;
    EXPECT_EQ(got[j].trailer_rad, expected[j].trailer_rad) << "sample " << j;
  }
  EXPECT_TRUE(test::steers_into_the_first_arc(expected));
}

TEST(DistributedExchangeTest, SidesDoNotAllocatePerSampleAfterTheFirst) {
  const reference::Path path = reference::paper_path();
  const LoopOptions options;
  Sides sides = make_sides(options.nmpc);
  InProcessPair pair(*sides.tractor, *sides.trailer);
  std::string loop_error;
  const auto loop = PaperLoop::create(path, options, loop_error);
  ASSERT_TRUE(loop) << loop_error;
  LoopSample sample;
  ASSERT_TRUE(loop->step(pair, sample));
  testing::AllocationCounter counter;
  for (int j = 0; j < 20; ++j) ASSERT_TRUE(loop->step(pair, sample));
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(pair.accepted());
}

TEST(TrailerSideTest, RefusesARequestWhoseNodeCountIsNotTheHorizonPlusOne) {
  Sides sides = make_sides();
  hitch_msg_TrailerRequest request = valid_request(*sides.tractor);
  request.nodes = 10;
  hitch_msg_TrailerPlan reply{};
  EXPECT_EQ(sides.trailer->answer(request, reply, nullptr), RequestRefusal::kNodeCount);
  EXPECT_EQ(reply.request_status, static_cast<std::uint8_t>(RequestRefusal::kNodeCount));
  EXPECT_EQ(reply.steps, 0);
  EXPECT_EQ(sides.trailer->refused(), 1u);
  EXPECT_EQ(sides.trailer->answered(), 0u);
  EXPECT_FALSE(sides.tractor->accept(reply));
}

TEST(TrailerSideTest, RefusesNonFiniteStateAndATractorPlanFromALaterSample) {
  Sides sides = make_sides();
  hitch_msg_TrailerRequest request = valid_request(*sides.tractor);
  hitch_msg_TrailerPlan reply{};
  request.trailer_x0[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sides.trailer->answer(request, reply, nullptr), RequestRefusal::kNonFinite);
  request.trailer_x0[2] = 0.0;
  request.tractor_plan_valid = true;
  request.tractor_plan_steps = 15;
  request.tractor_plan_sample = request.sample + 1;
  EXPECT_EQ(sides.trailer->answer(request, reply, nullptr), RequestRefusal::kPlanFromFuture);
  request.tractor_plan_sample = request.sample;
  request.tractor_plan_steps = 40;
  EXPECT_EQ(sides.trailer->answer(request, reply, nullptr), RequestRefusal::kPlanSteps);
  request.tractor_plan_valid = false;
  EXPECT_EQ(sides.trailer->answer(request, reply, nullptr), RequestRefusal::kAccepted);
  EXPECT_EQ(reply.steps, 15);
  EXPECT_EQ(reply.steer_now_rad, reply.steer_rad[0]);
}

TEST(TrailerSideTest, RefusesAHorizonLongerThanTheMessageHolds) {
  nmpc::NmpcConfig config;
  config.intervals = 40;
  std::string error;
  EXPECT_EQ(TrailerSide::create(config, error), nullptr);
  EXPECT_NE(error.find("exceeds"), std::string::npos) << error;
  EXPECT_EQ(TractorSide::create(config, error), nullptr);
}

TEST(TractorSideTest, MissingTrailerPlansFallBackToTheShiftedNewestPlanOrTheMeasuredSteering) {
  Sides sides = make_sides();
  TractorSide& tractor = *sides.tractor;
  valid_request(tractor);
  EXPECT_FALSE(tractor.have_trailer_plan());
  EXPECT_EQ(tractor.trailer_steering(0), -0.02);  // the measured trailer steering

  hitch_msg_TrailerPlan plan{};
  plan.sample = 0;
  plan.steps = 15;
  plan.steer_now_rad = 0.5;
  for (int j = 0; j < 15; ++j) plan.steer_rad[j] = 0.01 * j;
  ASSERT_TRUE(tractor.accept(plan));
  State x0 = State::Zero();
  for (std::uint32_t k = 1; k <= 3; ++k) tractor.request(k, x0, 0);  // samples 1..3 get no answer
  EXPECT_EQ(tractor.trailer_steering(0), 0.5);
  EXPECT_EQ(tractor.trailer_steering(3), 0.03);   // plan of 0 shifted by 3 intervals
  EXPECT_EQ(tractor.trailer_steering(40), 0.14);  // the last entry held

  hitch_msg_TrailerPlan stale = plan;
  EXPECT_FALSE(tractor.accept(stale));            // not newer than the plan it holds
  hitch_msg_TrailerPlan future = plan;
  future.sample = 4;
  EXPECT_FALSE(tractor.accept(future));           // sample 4 was never requested
  hitch_msg_TrailerPlan refused = plan;
  refused.sample = 2;
  refused.request_status = static_cast<std::uint8_t>(RequestRefusal::kNonFinite);
  EXPECT_FALSE(tractor.accept(refused));
  hitch_msg_TrailerPlan nan_plan = plan;
  nan_plan.sample = 2;
  nan_plan.steer_rad[4] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(tractor.accept(nan_plan));
  hitch_msg_TrailerPlan late = plan;
  late.sample = 2;                                 // a late answer for 2 is still newer
  EXPECT_TRUE(tractor.accept(late));
  EXPECT_EQ(tractor.trailer_plan_sample(), 2u);
  EXPECT_EQ(tractor.trailer_steering(3), 0.01);
}

}  // namespace
}  // namespace hitch::distributed
