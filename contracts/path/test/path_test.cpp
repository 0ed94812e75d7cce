#include "contracts/path/path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "contracts/path/paper_path.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::reference {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PathTest, PaperPathIsThreeLinesAndTwoHalfCircles) {
  const Path path = paper_path();
  EXPECT_EQ(path.segment_count(), 5);
  EXPECT_NEAR(path.length_m(), 90.0 + 20.0 * kPi, 1e-12);
}

TEST(PathTest, PointsOnTheFirstLineAreClosedForm) {
  const Path path = paper_path();
  const PathPoint point = path.at(12.5);
  EXPECT_NEAR(point.x_m, 12.5, 1e-12);
  EXPECT_NEAR(point.y_m, 0.0, 1e-12);
  EXPECT_NEAR(point.heading_rad, 0.0, 1e-12);
  EXPECT_EQ(point.curvature_1pm, 0.0);
  EXPECT_EQ(point.kind, SegmentKind::kStraight);
}

TEST(PathTest, PointsOnTheLeftArcAreClosedForm) {
  const Path path = paper_path();
  // Left arc: centre (30, 10), radius 10, from (30, 0) heading east to (30, 20) heading west.
  for (double phi : {0.1, kPi / 2.0, 2.5}) {
    const PathPoint point = path.at(30.0 + 10.0 * phi);
    EXPECT_NEAR(point.x_m, 30.0 + 10.0 * std::sin(phi), 1e-12);
    EXPECT_NEAR(point.y_m, 10.0 - 10.0 * std::cos(phi), 1e-12);
    EXPECT_NEAR(point.heading_rad, phi, 1e-12);
    EXPECT_NEAR(point.curvature_1pm, 0.1, 1e-15);
    EXPECT_EQ(point.kind, SegmentKind::kCurve);
  }
}

TEST(PathTest, PointsOnTheRightArcAreClosedForm) {
  const Path path = paper_path();
  // Right arc: centre (0, 30), from (0, 20) heading west, a quarter turn reaches (-10, 30) heading north.
  const PathPoint quarter = path.at(60.0 + 10.0 * kPi + 5.0 * kPi);
  EXPECT_NEAR(quarter.x_m, -10.0, 1e-12);
  EXPECT_NEAR(quarter.y_m, 30.0, 1e-12);
  EXPECT_NEAR(quarter.heading_rad, kPi / 2.0, 1e-12);
  EXPECT_NEAR(quarter.curvature_1pm, -0.1, 1e-15);
  EXPECT_EQ(quarter.kind, SegmentKind::kCurve);
}

TEST(PathTest, SecondLineRunsWestAtTwentyMetres) {
  const Path path = paper_path();
  const PathPoint point = path.at(30.0 + 10.0 * kPi + 10.0);
  EXPECT_NEAR(point.x_m, 20.0, 1e-12);
  EXPECT_NEAR(point.y_m, 20.0, 1e-12);
  EXPECT_NEAR(point.heading_rad, kPi, 1e-12);
  EXPECT_EQ(point.kind, SegmentKind::kStraight);
}

TEST(PathTest, EndPoseIsThirtyEastAtFortyNorthHeadingEast) {
  const Path path = paper_path();
  const PathPoint end = path.at(path.length_m());
  EXPECT_NEAR(end.x_m, 30.0, 1e-11);
  EXPECT_NEAR(end.y_m, 40.0, 1e-11);
  EXPECT_NEAR(end.heading_rad, 0.0, 1e-12);
}

TEST(PathTest, ArcLengthBeyondTheEndsIsClamped) {
  const Path path = paper_path();
  EXPECT_EQ(path.at(-5.0).s_m, 0.0);
  EXPECT_EQ(path.at(1e6).s_m, path.length_m());
  EXPECT_EQ(path.at(std::numeric_limits<double>::quiet_NaN()).s_m, 0.0);
}

TEST(PathTest, ExplicitStartPoseRotatesAndShiftsThePath) {
  const std::vector<SegmentSpec> segments{SegmentSpec::line(4.0), SegmentSpec::arc(2.0, -90.0)};
  std::string error;
  const auto built = Path::create(PathStart{1.0, 2.0, kPi / 2.0}, segments, error);
  ASSERT_TRUE(built) << error;
  const Path& path = *built;
  const PathPoint end = path.at(path.length_m());
  // North 4 m to (1, 6), then a right quarter turn of radius 2 ends at (3, 8) heading east.
  EXPECT_NEAR(end.x_m, 3.0, 1e-12);
  EXPECT_NEAR(end.y_m, 8.0, 1e-12);
  EXPECT_NEAR(end.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(path.length_m(), 4.0 + kPi, 1e-12);
}

TEST(PathTest, ClosestPointMatchesDenseSamplingOnRandomPositions) {
  const Path path = paper_path();
  constexpr double kStep_m = 0.002;
  std::vector<PathPoint> samples;
  for (double s = 0.0; s <= path.length_m(); s += kStep_m) samples.push_back(path.at(s));
  samples.push_back(path.at(path.length_m()));

  std::mt19937 rng(42);
  std::uniform_real_distribution<double> x_dist(-15.0, 45.0);
  std::uniform_real_distribution<double> y_dist(-10.0, 50.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double x = x_dist(rng);
    const double y = y_dist(rng);
    double brute_m = std::numeric_limits<double>::infinity();
    for (const PathPoint& sample : samples) brute_m = std::min(brute_m, std::hypot(x - sample.x_m, y - sample.y_m));
    const ClosestPoint closest = path.closest(x, y);
    // Never farther than a sample (the analytic answer is the true minimum), and the samples
    // are at most half a step from it.
    EXPECT_LE(closest.distance_m, brute_m + 1e-12) << "at (" << x << ", " << y << ")";
    EXPECT_GE(closest.distance_m, brute_m - kStep_m) << "at (" << x << ", " << y << ")";
    const PathPoint on_path = path.at(closest.point.s_m);
    EXPECT_NEAR(std::hypot(x - on_path.x_m, y - on_path.y_m), closest.distance_m, 1e-9);
  }
}

TEST(PathTest, LateralErrorIsPositiveLeftOfThePath) {
  const Path path = paper_path();
  EXPECT_NEAR(path.closest(10.0, 0.5).lateral_error_m, 0.5, 1e-12);
  EXPECT_NEAR(path.closest(10.0, -0.5).lateral_error_m, -0.5, 1e-12);
  // Inside the left arc is its left side; outside the right arc is its left side too.
  const ClosestPoint inside_left_arc = path.closest(39.0, 10.0);
  EXPECT_NEAR(inside_left_arc.lateral_error_m, 1.0, 1e-12);
  EXPECT_EQ(inside_left_arc.point.kind, SegmentKind::kCurve);
  EXPECT_NEAR(path.closest(-11.0, 30.0).lateral_error_m, 1.0, 1e-12);
}

TEST(PathTest, ClosestPointAtAnArcCentreIsFiniteAndOnTheRadius) {
  const Path path = paper_path();
  const ClosestPoint closest = path.closest(30.0, 10.0);
  EXPECT_NEAR(closest.distance_m, 10.0, 1e-12);
  EXPECT_GE(closest.point.s_m, 30.0 - 1e-12);
  EXPECT_LE(closest.point.s_m, 30.0 + 10.0 * kPi + 1e-12);
  EXPECT_TRUE(std::isfinite(closest.lateral_error_m));
}

TEST(PathTest, ClosestPointAtAJoinIsTheJoin) {
  const Path path = paper_path();
  const ClosestPoint closest = path.closest(30.0, -1.0);
  EXPECT_NEAR(closest.point.s_m, 30.0, 1e-12);
  EXPECT_NEAR(closest.distance_m, 1.0, 1e-12);
  EXPECT_NEAR(closest.lateral_error_m, -1.0, 1e-12);
}

TEST(PathTest, ClosestPointBeyondTheStartIsTheStart) {
  const Path path = paper_path();
  const ClosestPoint closest = path.closest(-3.0, 0.0);
  EXPECT_EQ(closest.point.s_m, 0.0);
  EXPECT_NEAR(closest.distance_m, 3.0, 1e-12);
}

TEST(PathTest, HintKeepsTheSearchOnTheCurrentPass) {
  const Path path = paper_path();
  // (15, 11) is 9 m from the westbound line and 11 m from the first one.
  const ClosestPoint global = path.closest(15.0, 11.0);
  EXPECT_NEAR(global.distance_m, 9.0, 1e-12);
  const ClosestPoint hinted = path.closest_near(15.0, 11.0, 14.0, 5.0);
  EXPECT_NEAR(hinted.point.s_m, 15.0, 1e-12);
  EXPECT_NEAR(hinted.distance_m, 11.0, 1e-12);
  EXPECT_EQ(hinted.point.kind, SegmentKind::kStraight);
}

TEST(PathTest, HintWindowIsRespectedAtItsEdge) {
  const Path path = paper_path();
  const ClosestPoint hinted = path.closest_near(20.0, 0.0, 10.0, 5.0);
  EXPECT_NEAR(hinted.point.s_m, 15.0, 1e-12);
}

TEST(PathTest, ValidationNamesTheBadSegment) {
  const PathStart start{};
  const std::vector<SegmentSpec> bad_radius{SegmentSpec::line(5.0), SegmentSpec::arc(-1.0, 90.0)};
  const auto error = Path::validate(start, bad_radius);
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->find("segment 1"), std::string::npos);
  EXPECT_NE(error->find("radius_m"), std::string::npos);
  std::string create_error;
  EXPECT_FALSE(Path::create(start, bad_radius, create_error).has_value());
  EXPECT_EQ(create_error, *error);
}

TEST(PathTest, ValidationRejectsZeroLengthNonFiniteAndEmpty) {
  const PathStart start{};
  EXPECT_TRUE(Path::validate(start, std::vector<SegmentSpec>{SegmentSpec::line(0.0)}).has_value());
  EXPECT_TRUE(Path::validate(start, std::vector<SegmentSpec>{SegmentSpec::line(-2.0)}).has_value());
  EXPECT_TRUE(Path::validate(start, std::vector<SegmentSpec>{
                                        SegmentSpec::line(std::numeric_limits<double>::infinity())})
                  .has_value());
  EXPECT_TRUE(Path::validate(start, std::vector<SegmentSpec>{SegmentSpec::arc(5.0, 0.0)}).has_value());
  EXPECT_TRUE(Path::validate(start, std::vector<SegmentSpec>{SegmentSpec::arc(5.0, 400.0)}).has_value());
  EXPECT_TRUE(Path::validate(PathStart{std::nan(""), 0.0, 0.0}, kPaperSegments).has_value());
  EXPECT_TRUE(Path::validate(start, std::vector<SegmentSpec>{}).has_value());
  EXPECT_FALSE(Path::validate(start, kPaperSegments).has_value());
}

TEST(PathTest, TractorTurningLimitIsTwoMetres) {
  EXPECT_NEAR(tractor_min_turn_radius_m(), 1.4 / std::tan(35.0 * kPi / 180.0), 1e-12);
  EXPECT_NEAR(tractor_min_turn_radius_m(), 2.0, 1e-3);
  EXPECT_TRUE(respects_turn_radius(paper_path(), tractor_min_turn_radius_m()));
  const std::vector<SegmentSpec> tight{SegmentSpec::line(5.0), SegmentSpec::arc(1.5, 90.0)};
  std::string error;
  const auto built = Path::create(PathStart{}, tight, error);
  ASSERT_TRUE(built) << error;
  const Path& tight_path = *built;
  EXPECT_EQ(tight_path.min_turn_radius_m(), 1.5);
  EXPECT_FALSE(respects_turn_radius(tight_path, tractor_min_turn_radius_m()));
}

TEST(PathTest, QueriesDoNotAllocate) {
  const Path path = paper_path();
  double sink = 0.0;
  hitch::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    sink += path.at(1.5 * i).x_m;
    sink += path.closest(0.3 * i, 0.4 * i).distance_m;
    sink += path.closest_near(0.3 * i, 0.1, 0.3 * i, 5.0).distance_m;
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hitch::reference
