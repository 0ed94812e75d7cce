#include "components/reference/tracking_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "contracts/path/paper_path.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::reference {
namespace {

using Nodes = std::array<PathPoint, 16>;

// A reference the test needs; a refused configuration fails the test with its error.
TrackingReference make_reference(const Path& path, const ReferenceConfig& config) {
  std::string error;
  const auto reference = TrackingReference::create(path, config, error);
  if (!reference) throw std::runtime_error("TrackingReference::create refused: " + error);
  return *reference;
}

TEST(TrackingReferenceTest, PreviewNodesAreSpeedTimesDtApartFromTheClosestPoint) {
  const Path path = paper_path();
  TrackingReference reference = make_reference(path, ReferenceConfig{});
  Nodes tractor{}, trailer{};
  const TrackedPoses poses{{5.0, 0.3}, 0.0, {2.5, -0.1}};
  ASSERT_EQ(reference.update(poses, 1.0, tractor, trailer), ReferenceStatus::kOk);
  for (std::size_t k = 0; k < tractor.size(); ++k) {
    EXPECT_NEAR(tractor[k].s_m, 5.0 + 0.2 * static_cast<double>(k), 1e-12);
    EXPECT_NEAR(tractor[k].x_m, 5.0 + 0.2 * static_cast<double>(k), 1e-12);
    EXPECT_NEAR(tractor[k].y_m, 0.0, 1e-12);
    EXPECT_NEAR(trailer[k].s_m, 2.5 + 0.2 * static_cast<double>(k), 1e-12);
  }
  EXPECT_NEAR(reference.tractor_closest().lateral_error_m, 0.3, 1e-12);
}

TEST(TrackingReferenceTest, PreviewFollowsTheArcAtThePlannedSpeed) {
  const Path path = paper_path();
  ReferenceConfig config;
  config.node_dt_s = 0.25;
  config.horizon = 4;
  TrackingReference reference = make_reference(path, config);
  std::array<PathPoint, 5> tractor{}, trailer{};
  const PathPoint start = path.at(40.0);
  ASSERT_EQ(reference.update({{start.x_m, start.y_m}, start.heading_rad, {start.x_m, start.y_m}}, 2.0, tractor, trailer),
            ReferenceStatus::kOk);
  for (std::size_t k = 0; k < tractor.size(); ++k) {
    const PathPoint expected = path.at(40.0 + 0.5 * static_cast<double>(k));
    EXPECT_NEAR(tractor[k].x_m, expected.x_m, 1e-9);
    EXPECT_NEAR(tractor[k].y_m, expected.y_m, 1e-9);
    EXPECT_EQ(tractor[k].kind, SegmentKind::kCurve);
  }
}

TEST(TrackingReferenceTest, PreviewIsClampedAtThePathEnd) {
  const Path path = paper_path();
  TrackingReference reference = make_reference(path, ReferenceConfig{});
  Nodes tractor{}, trailer{};
  const PathPoint near_end = path.at(path.length_m() - 1.0);
  ASSERT_EQ(reference.update({{near_end.x_m, near_end.y_m}, 0.0, {near_end.x_m, near_end.y_m}}, 1.0, tractor, trailer),
            ReferenceStatus::kOk);
  EXPECT_NEAR(tractor[5].s_m, path.length_m(), 1e-9);
  EXPECT_EQ(tractor[15].s_m, path.length_m());
  EXPECT_NEAR(tractor[15].x_m, 30.0, 1e-9);
  EXPECT_NEAR(tractor[15].y_m, 40.0, 1e-9);
}

TEST(TrackingReferenceTest, LookaheadTargetIsAheadOfTheFrontAxle) {
  const Path path = paper_path();
  ReferenceConfig config;
  config.mode = ReferenceMode::kLookahead;
  TrackingReference reference = make_reference(path, config);
  Nodes tractor{}, trailer{};
  const double theta = 0.3;
  ASSERT_EQ(reference.update({{5.0, 0.2}, theta, {3.0, 0.1}}, 1.0, tractor, trailer), ReferenceStatus::kOk);
  // Front axle at x = 5 + 1.4 cos(0.3); its closest point on the eastbound line shares its x.
  const double front_axle_x = 5.0 + 1.4 * std::cos(theta);
  EXPECT_NEAR(reference.tractor_closest().point.s_m, front_axle_x, 1e-12);
  for (const PathPoint& node : tractor) {
    EXPECT_NEAR(node.x_m, front_axle_x + 1.6, 1e-12);
    EXPECT_NEAR(node.y_m, 0.0, 1e-12);
  }
}

TEST(TrackingReferenceTest, LookaheadTrailerTargetIsWhereTheTrailerIsWhenTheTractorReachesItsTarget) {
  const Path path = paper_path();
  ReferenceConfig config;
  config.mode = ReferenceMode::kLookahead;
  TrackingReference reference = make_reference(path, config);
  Nodes tractor{}, trailer{};
  // Aligned on the first line, rear axle at 5 m, trailer 2.4 m behind it.
  ASSERT_EQ(reference.update({{5.0, 0.0}, 0.0, {2.6, 0.0}}, 1.0, tractor, trailer), ReferenceStatus::kOk);
  // The rear axle's target is L_t + 1.6 = 3 m ahead of it; the trailer's the same 3 m ahead of
  // the trailer, so the two targets are as far apart as the bodies are.
  EXPECT_NEAR(tractor[0].s_m - 5.0, 3.0, 1e-12);
  for (const PathPoint& node : trailer) EXPECT_NEAR(node.s_m, 2.6 + 3.0, 1e-12);
  EXPECT_NEAR(tractor[0].s_m - trailer[0].s_m, 5.0 - 2.6, 1e-12);
  // On the arc, the trailer's target is on the path, its own closest point advanced by 3 m.
  const PathPoint rear = path.at(40.0);
  const PathPoint trailer_on_path = path.at(37.6);
  reference.reset();
  ASSERT_EQ(reference.update({{rear.x_m, rear.y_m}, rear.heading_rad, {trailer_on_path.x_m, trailer_on_path.y_m}}, 1.0,
                             tractor, trailer),
            ReferenceStatus::kOk);
  EXPECT_NEAR(trailer[0].s_m, 37.6 + 3.0, 1e-9);
  EXPECT_EQ(trailer[0].kind, SegmentKind::kCurve);
}

TEST(TrackingReferenceTest, LookaheadDistanceIsConfigurable) {
  const Path path = paper_path();
  ReferenceConfig config;
  config.mode = ReferenceMode::kLookahead;
  config.lookahead_m = 3.0;
  TrackingReference reference = make_reference(path, config);
  Nodes tractor{}, trailer{};
  ASSERT_EQ(reference.update({{10.0, 0.0}, 0.0, {8.0, 0.0}}, 1.0, tractor, trailer), ReferenceStatus::kOk);
  EXPECT_NEAR(tractor[0].s_m, 10.0 + 1.4 + 3.0, 1e-12);
}

TEST(TrackingReferenceTest, HintKeepsTheTrackerOnItsPass) {
  const Path path = paper_path();
  TrackingReference reference = make_reference(path, ReferenceConfig{});
  Nodes tractor{}, trailer{};
  ASSERT_EQ(reference.update({{14.0, 8.0}, 0.0, {12.0, 8.0}}, 1.0, tractor, trailer), ReferenceStatus::kOk);
  EXPECT_NEAR(reference.tractor_closest().point.s_m, 14.0, 1e-12);
  // Drifted to 11 m off: the westbound line is nearer now, but the tracker is on the first pass.
  ASSERT_EQ(reference.update({{15.0, 11.0}, 0.0, {13.0, 11.0}}, 1.0, tractor, trailer), ReferenceStatus::kOk);
  EXPECT_NEAR(reference.tractor_closest().point.s_m, 15.0, 1e-12);
  reference.reset();
  ASSERT_EQ(reference.update({{15.0, 11.0}, 0.0, {13.0, 11.0}}, 1.0, tractor, trailer), ReferenceStatus::kOk);
  EXPECT_GT(reference.tractor_closest().point.s_m, 60.0);
}

TEST(TrackingReferenceTest, NonFiniteInputLeavesOutputsUntouched) {
  const Path path = paper_path();
  TrackingReference reference = make_reference(path, ReferenceConfig{});
  Nodes tractor{}, trailer{};
  tractor[3].x_m = 123.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(reference.update({{nan, 0.0}, 0.0, {0.0, 0.0}}, 1.0, tractor, trailer), ReferenceStatus::kNonFiniteInput);
  EXPECT_EQ(reference.update({{1.0, 0.0}, 0.0, {0.0, 0.0}}, nan, tractor, trailer), ReferenceStatus::kNonFiniteInput);
  EXPECT_EQ(tractor[3].x_m, 123.0);
}

TEST(TrackingReferenceTest, WrongOutputSizeIsReported) {
  const Path path = paper_path();
  TrackingReference reference = make_reference(path, ReferenceConfig{});
  std::array<PathPoint, 15> too_short{};
  Nodes trailer{};
  EXPECT_EQ(reference.update({{1.0, 0.0}, 0.0, {0.0, 0.0}}, 1.0, too_short, trailer), ReferenceStatus::kBadOutputSize);
}

// Each refused configuration gives no reference and an error naming the bad setting.
TEST(TrackingReferenceTest, InvalidConfigurationIsRejectedNamingTheSetting) {
  const Path path = paper_path();
  const auto refused = [&path](const ReferenceConfig& config, const std::string& key) {
    std::string error;
    const bool made = TrackingReference::create(path, config, error) != nullptr;
    EXPECT_FALSE(made) << key;
    EXPECT_NE(error.find(key), std::string::npos) << "'" << error << "' does not name " << key;
  };
  ReferenceConfig config;
  config.horizon = 0;
  refused(config, "horizon");
  config = ReferenceConfig{};
  config.node_dt_s = std::numeric_limits<double>::quiet_NaN();
  refused(config, "node_dt_s");
  config = ReferenceConfig{};
  config.lookahead_m = -0.1;
  refused(config, "lookahead_m");
  config = ReferenceConfig{};
  config.tractor_wheelbase_m = 0.0;
  refused(config, "tractor_wheelbase_m");
  config = ReferenceConfig{};
  config.hint_window_m = std::numeric_limits<double>::infinity();
  refused(config, "hint_window_m");
}

TEST(TrackingReferenceTest, UpdateDoesNotAllocate) {
  const Path path = paper_path();
  for (ReferenceMode mode : {ReferenceMode::kPreview, ReferenceMode::kLookahead}) {
    ReferenceConfig config;
    config.mode = mode;
    TrackingReference reference = make_reference(path, config);
    Nodes tractor{}, trailer{};
    hitch::testing::AllocationCounter counter;
    for (int i = 0; i < 50; ++i) {
      const PathPoint p = path.at(0.5 * i);
      reference.update({{p.x_m, p.y_m + 0.1}, p.heading_rad, {p.x_m - 1.0, p.y_m}}, 1.0, tractor, trailer);
    }
    EXPECT_EQ(counter.allocations(), 0u);
  }
}

}  // namespace
}  // namespace hitch::reference
