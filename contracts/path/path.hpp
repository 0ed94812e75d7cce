#pragma once
// A planar path of straight lines and circular arcs, parameterised by arc length s. Built once
// at set-up (that is the only allocation); every query afterwards is allocation-free, noexcept
// and clamps s to [0, length_m()].
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hitch::reference {

enum class SegmentKind : std::uint8_t { kStraight, kCurve };

constexpr const char* to_string(SegmentKind kind) noexcept {
  return kind == SegmentKind::kStraight ? "straight" : "curve";
}

struct PathStart {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

// One segment as a scenario file writes it: `line {length_m}` or `arc {radius_m, angle_deg}`,
// a positive arc angle turning left.
struct SegmentSpec {
  SegmentKind kind = SegmentKind::kStraight;
  double length_m = 0.0;   // line only
  double radius_m = 0.0;   // arc only
  double angle_deg = 0.0;  // arc only

  static constexpr SegmentSpec line(double length_m) { return {SegmentKind::kStraight, length_m, 0.0, 0.0}; }
  static constexpr SegmentSpec arc(double radius_m, double angle_deg) {
    return {SegmentKind::kCurve, 0.0, radius_m, angle_deg};
  }
};

struct PathPoint {
  double s_m = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double curvature_1pm = 0.0;  // signed, positive turning left
  SegmentKind kind = SegmentKind::kStraight;
};

struct ClosestPoint {
  PathPoint point;
  double distance_m = 0.0;       // Euclidean distance from the query position to `point`
  double lateral_error_m = 0.0;  // component along the path's left normal: > 0 left of the path
};

class Path {
 public:
  // The path, or empty with `error` set to validate()'s message.
  static std::optional<Path> create(PathStart start, std::span<const SegmentSpec> segments,
                                    std::string& error);

  // Empty when the description is valid, otherwise what is wrong and in which segment:
  // at least one segment, every number finite, lengths and radii > 0, arc angles non-zero and
  // at most one turn.
  static std::optional<std::string> validate(const PathStart& start,
                                             std::span<const SegmentSpec> segments);

  double length_m() const noexcept { return length_m_; }
  int segment_count() const noexcept { return static_cast<int>(segments_.size()); }
  PathStart start() const noexcept { return start_; }

  PathPoint at(double s_m) const noexcept;

  // Closest point of the whole path. Ties (a position at an arc's centre, equidistant joins)
  // resolve to the smallest s, so the answer is deterministic.
  ClosestPoint closest(double x_m, double y_m) const noexcept;
  // Closest point among s in [hint_s_m - window_m, hint_s_m + window_m]: a tracker passes its
  // last s so that, where the path comes back near itself, it does not jump to another pass.
  ClosestPoint closest_near(double x_m, double y_m, double hint_s_m, double window_m) const noexcept;

  // Smallest arc radius (infinity for a path of lines only).
  double min_turn_radius_m() const noexcept;

 private:
  friend Path paper_path();

  // Builds a description validate() accepts.
  Path(PathStart start, std::span<const SegmentSpec> segments);

  struct Segment {
    SegmentKind kind;
    double s_begin_m;
    double length_m;
    double x_m, y_m, heading_rad;  // pose at the segment's start
    double curvature_1pm;          // signed; 0 for a line
    double centre_x_m, centre_y_m; // arcs only
  };

  PathPoint point_on(const Segment& segment, double local_s_m) const noexcept;
  ClosestPoint closest_in(double x_m, double y_m, double s_lo_m, double s_hi_m) const noexcept;

  PathStart start_;
  std::vector<Segment> segments_;
  double length_m_ = 0.0;
};

// Smallest radius the tractor can drive: wheelbase / tan(max steering); 1.4 m / tan(35 deg)
// = 2.0 m for the paper's tractor. A path with a tighter arc cannot be tracked.
double tractor_min_turn_radius_m(double wheelbase_m = 1.4, double max_steering_rad = 0.6108652381980153);

// True when every arc of the path is at least the tractor's minimum turn radius.
bool respects_turn_radius(const Path& path, double min_turn_radius_m);

}  // namespace hitch::reference
