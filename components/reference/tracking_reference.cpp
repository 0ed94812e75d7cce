#include "components/reference/tracking_reference.hpp"

#include <cmath>
#include <string>

namespace hitch::reference {

PathPoint lookahead_target(const Path& path, const ClosestPoint& front_axle_closest, double lookahead_m) noexcept {
  return path.at(front_axle_closest.point.s_m + lookahead_m);
}

PathPoint trailer_lookahead_target(const Path& path, const ClosestPoint& trailer_closest, double advance_m) noexcept {
  return path.at(trailer_closest.point.s_m + advance_m);
}

void preview_points(const Path& path, double s0_m, double speed_mps, double node_dt_s,
                    std::span<PathPoint> out) noexcept {
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k] = path.at(s0_m + speed_mps * node_dt_s * static_cast<double>(k));
  }
}

namespace {

bool finite_positive(double value) noexcept { return std::isfinite(value) && value > 0.0; }

}  // namespace

std::string validate(const ReferenceConfig& c) {
  if (c.horizon < 1) return "reference: horizon must be >= 1, got " + std::to_string(c.horizon);
  if (!finite_positive(c.node_dt_s)) return "reference: node_dt_s must be finite and > 0";
  if (!std::isfinite(c.lookahead_m) || !(c.lookahead_m >= 0.0)) return "reference: lookahead_m must be finite and >= 0";
  if (!finite_positive(c.tractor_wheelbase_m)) return "reference: tractor_wheelbase_m must be finite and > 0";
  if (!finite_positive(c.hint_window_m)) return "reference: hint_window_m must be finite and > 0";
  return {};
}

std::unique_ptr<TrackingReference> TrackingReference::create(const Path& path, const ReferenceConfig& config,
                                                             std::string& error) {
  error = validate(config);
  if (!error.empty()) return nullptr;
  return std::unique_ptr<TrackingReference>(new TrackingReference(path, config));
}

ClosestPoint TrackingReference::find(const BodyPosition& position, double hint_s_m) const noexcept {
  return have_hint_ ? path_.closest_near(position.x_m, position.y_m, hint_s_m, config_.hint_window_m)
                    : path_.closest(position.x_m, position.y_m);
}

ReferenceStatus TrackingReference::update(const TrackedPoses& poses, double speed_mps,
                                          std::span<PathPoint> tractor_out,
                                          std::span<PathPoint> trailer_out) noexcept {
  const auto nodes = static_cast<std::size_t>(config_.horizon) + 1;
  if (tractor_out.size() != nodes || trailer_out.size() != nodes) {
    return ReferenceStatus::kBadOutputSize;
  }
  const bool finite = std::isfinite(poses.tractor.x_m) && std::isfinite(poses.tractor.y_m) &&
                      std::isfinite(poses.tractor_heading_rad) && std::isfinite(poses.trailer.x_m) &&
                      std::isfinite(poses.trailer.y_m) && std::isfinite(speed_mps);
  if (!finite) {
    return ReferenceStatus::kNonFiniteInput;
  }

  if (config_.mode == ReferenceMode::kPreview) {
    tractor_closest_ = find(poses.tractor, tractor_closest_.point.s_m);
    trailer_closest_ = find(poses.trailer, trailer_closest_.point.s_m);
    preview_points(path_, tractor_closest_.point.s_m, speed_mps, config_.node_dt_s, tractor_out);
    preview_points(path_, trailer_closest_.point.s_m, speed_mps, config_.node_dt_s, trailer_out);
  } else {
    const BodyPosition front_axle{
        poses.tractor.x_m + config_.tractor_wheelbase_m * std::cos(poses.tractor_heading_rad),
        poses.tractor.y_m + config_.tractor_wheelbase_m * std::sin(poses.tractor_heading_rad)};
    tractor_closest_ = find(front_axle, tractor_closest_.point.s_m);
    trailer_closest_ = find(poses.trailer, trailer_closest_.point.s_m);
    const PathPoint tractor_target = lookahead_target(path_, tractor_closest_, config_.lookahead_m);
    const PathPoint trailer_target =
        trailer_lookahead_target(path_, trailer_closest_, config_.tractor_wheelbase_m + config_.lookahead_m);
    for (std::size_t k = 0; k < nodes; ++k) {
      tractor_out[k] = tractor_target;
      trailer_out[k] = trailer_target;
    }
  }
  have_hint_ = true;
  return ReferenceStatus::kOk;
}

}  // namespace hitch::reference
