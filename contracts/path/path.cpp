#include "contracts/path/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hitch::reference {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

double wrap_to_two_pi(double angle_rad) {
  double wrapped = std::fmod(angle_rad, 2.0 * std::numbers::pi);
  return wrapped < 0.0 ? wrapped + 2.0 * std::numbers::pi : wrapped;
}

}  // namespace

std::optional<std::string> Path::validate(const PathStart& start,
                                          std::span<const SegmentSpec> segments) {
  if (!std::isfinite(start.x_m) || !std::isfinite(start.y_m) || !std::isfinite(start.heading_rad)) {
    return "path start: x_m, y_m and heading must be finite";
  }
  if (segments.empty()) {
    return "path: at least one segment is needed";
  }
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const SegmentSpec& spec = segments[i];
    const std::string where = "path segment " + std::to_string(i) + ": ";
    if (spec.kind == SegmentKind::kStraight) {
      if (!std::isfinite(spec.length_m) || spec.length_m <= 0.0) {
        return where + "line length_m must be finite and > 0";
      }
    } else {
      if (!std::isfinite(spec.radius_m) || spec.radius_m <= 0.0) {
        return where + "arc radius_m must be finite and > 0";
      }
      // One turn at most: the closest-point search unwraps polar angles over a single turn.
      if (!std::isfinite(spec.angle_deg) || spec.angle_deg == 0.0 || std::abs(spec.angle_deg) > 360.0) {
        return where + "arc angle_deg must be finite, non-zero and within [-360, 360]";
      }
    }
  }
  return std::nullopt;
}

std::optional<Path> Path::create(PathStart start, std::span<const SegmentSpec> segments,
                                 std::string& error) {
  if (auto problem = validate(start, segments)) {
    error = std::move(*problem);
    return std::nullopt;
  }
  return Path(start, segments);
}

Path::Path(PathStart start, std::span<const SegmentSpec> segments) : start_(start) {
  segments_.reserve(segments.size());
  double x_m = start.x_m;
  double y_m = start.y_m;
  double heading_rad = start.heading_rad;
  double s_m = 0.0;
  for (const SegmentSpec& spec : segments) {
    Segment segment{};
    segment.kind = spec.kind;
    segment.s_begin_m = s_m;
    segment.x_m = x_m;
    segment.y_m = y_m;
    segment.heading_rad = heading_rad;
    if (spec.kind == SegmentKind::kStraight) {
      segment.length_m = spec.length_m;
      segment.curvature_1pm = 0.0;
    } else {
      const double turn = spec.angle_deg > 0.0 ? 1.0 : -1.0;
      segment.length_m = spec.radius_m * std::abs(spec.angle_deg) * kDegToRad;
      segment.curvature_1pm = turn / spec.radius_m;
      // The centre lies on the left normal for a left turn, on the right normal otherwise.
      segment.centre_x_m = x_m - turn * spec.radius_m * std::sin(heading_rad);
      segment.centre_y_m = y_m + turn * spec.radius_m * std::cos(heading_rad);
    }
    segments_.push_back(segment);
    const PathPoint end = point_on(segment, segment.length_m);
    x_m = end.x_m;
    y_m = end.y_m;
    heading_rad = end.heading_rad;
    s_m += segment.length_m;
  }
  length_m_ = s_m;
}

PathPoint Path::point_on(const Segment& segment, double local_s_m) const noexcept {
  PathPoint point;
  point.s_m = segment.s_begin_m + local_s_m;
  point.kind = segment.kind;
  point.curvature_1pm = segment.curvature_1pm;
  if (segment.kind == SegmentKind::kStraight) {
    point.x_m = segment.x_m + local_s_m * std::cos(segment.heading_rad);
    point.y_m = segment.y_m + local_s_m * std::sin(segment.heading_rad);
    point.heading_rad = segment.heading_rad;
  } else {
    // Exact circle: heading advances by kappa * s; the position follows from the centre.
    const double radius_m = 1.0 / std::abs(segment.curvature_1pm);
    const double turn = segment.curvature_1pm > 0.0 ? 1.0 : -1.0;
    point.heading_rad = segment.heading_rad + segment.curvature_1pm * local_s_m;
    point.x_m = segment.centre_x_m + turn * radius_m * std::sin(point.heading_rad);
    point.y_m = segment.centre_y_m - turn * radius_m * std::cos(point.heading_rad);
  }
  return point;
}

PathPoint Path::at(double s_m) const noexcept {
  const double s_clamped = std::clamp(std::isnan(s_m) ? 0.0 : s_m, 0.0, length_m_);
  // Few segments: a linear scan is cheaper than a binary search and obviously correct.
  const Segment* holder = &segments_.back();
  for (const Segment& segment : segments_) {
    if (s_clamped <= segment.s_begin_m + segment.length_m) {
      holder = &segment;
      break;
    }
  }
  return point_on(*holder, std::clamp(s_clamped - holder->s_begin_m, 0.0, holder->length_m));
}

ClosestPoint Path::closest_in(double x_m, double y_m, double s_lo_m, double s_hi_m) const noexcept {
  ClosestPoint best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (const Segment& segment : segments_) {
    const double lo = std::max(s_lo_m, segment.s_begin_m) - segment.s_begin_m;
    const double hi = std::min(s_hi_m, segment.s_begin_m + segment.length_m) - segment.s_begin_m;
    if (hi < lo) {
      continue;
    }
    double local_s_m = lo;
    if (segment.kind == SegmentKind::kStraight) {
      const double along_m = (x_m - segment.x_m) * std::cos(segment.heading_rad) +
                             (y_m - segment.y_m) * std::sin(segment.heading_rad);
      local_s_m = std::clamp(along_m, lo, hi);
    } else {
      const double dx = x_m - segment.centre_x_m;
      const double dy = y_m - segment.centre_y_m;
      const double radius_m = 1.0 / std::abs(segment.curvature_1pm);
      // At the centre every arc point is equally far: keep lo (smallest s). Otherwise the
      // unconstrained optimum is the radial projection; outside [lo, hi] the nearer end wins.
      if (std::hypot(dx, dy) > 1e-12 * radius_m) {
        const double turn = segment.curvature_1pm > 0.0 ? 1.0 : -1.0;
        const double start_polar = std::atan2(segment.y_m - segment.centre_y_m,
                                              segment.x_m - segment.centre_x_m);
        const double swept = wrap_to_two_pi(turn * (std::atan2(dy, dx) - start_polar));
        const double projected_m = swept * radius_m;
        if (projected_m >= lo && projected_m <= hi) {
          local_s_m = projected_m;
        } else {
          const PathPoint a = point_on(segment, lo);
          const PathPoint b = point_on(segment, hi);
          local_s_m = std::hypot(x_m - b.x_m, y_m - b.y_m) < std::hypot(x_m - a.x_m, y_m - a.y_m) ? hi : lo;
        }
      }
    }
    const PathPoint candidate = point_on(segment, local_s_m);
    const double distance_m = std::hypot(x_m - candidate.x_m, y_m - candidate.y_m);
    if (distance_m < best.distance_m) {
      best.point = candidate;
      best.distance_m = distance_m;
    }
  }
  best.lateral_error_m = -(x_m - best.point.x_m) * std::sin(best.point.heading_rad) +
                         (y_m - best.point.y_m) * std::cos(best.point.heading_rad);
  return best;
}

ClosestPoint Path::closest(double x_m, double y_m) const noexcept {
  return closest_in(x_m, y_m, 0.0, length_m_);
}

ClosestPoint Path::closest_near(double x_m, double y_m, double hint_s_m, double window_m) const noexcept {
  const double hint = std::clamp(std::isfinite(hint_s_m) ? hint_s_m : 0.0, 0.0, length_m_);
  const double half = std::isfinite(window_m) ? std::max(window_m, 0.0) : length_m_;
  return closest_in(x_m, y_m, std::max(0.0, hint - half), std::min(length_m_, hint + half));
}

double Path::min_turn_radius_m() const noexcept {
  double radius_m = std::numeric_limits<double>::infinity();
  for (const Segment& segment : segments_) {
    if (segment.kind == SegmentKind::kCurve) {
      radius_m = std::min(radius_m, 1.0 / std::abs(segment.curvature_1pm));
    }
  }
  return radius_m;
}

double tractor_min_turn_radius_m(double wheelbase_m, double max_steering_rad) {
  return wheelbase_m / std::tan(max_steering_rad);
}

bool respects_turn_radius(const Path& path, double min_turn_radius_m) {
  return path.min_turn_radius_m() >= min_turn_radius_m;
}

}  // namespace hitch::reference
