#pragma once
// What the NMPC tracks: for each body (tractor rear-axle centre, trailer centre) one path point
// per shooting node. Two modes (scenario key `reference`):
//  - preview (default): node k gets the point the body should reach at t_k = k dt at the planned
//    speed, s_k = s_closest + v t_k, clamped at the path's end;
//  - lookahead (paper section 4.4): every node gets one target, `lookahead_m` (1.6 m) ahead of
//    the closest path point to the tractor's FRONT axle (rear axle + L_t along theta). The
//    paper does not say how the trailer's target was placed. The trailer gets the point it
//    reaches when the tractor's rear axle (the point the NMPC tracks) reaches its target: its
//    own closest point advanced by the same arc length, L_t + lookahead_m. So both targets are
//    a pose pair the vehicle can occupy together on the path. (A target only lookahead_m ahead
//    of the trailer, as before, put the two targets L_t further apart than the bodies can be:
//    on the arcs the trailer's controller pulled it off the path, 4.8 m in hitch demo.)
// Each body keeps its last s as a hint, so that a closest-point search never jumps to another
// pass of the path; the first update (or one after reset()) searches the whole path.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "contracts/path/path.hpp"
#include "contracts/reference_mode.hpp"

namespace hitch::reference {

using contracts::ReferenceMode;

enum class ReferenceStatus : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,  // a pose or the speed is NaN/Inf: outputs untouched, hints kept
  kBadOutputSize,   // an output span does not hold horizon + 1 points: outputs untouched
};

struct ReferenceConfig {
  ReferenceMode mode = ReferenceMode::kPreview;
  double lookahead_m = 1.6;
  double tractor_wheelbase_m = 1.4;  // L_t
  double node_dt_s = 0.2;
  int horizon = 15;                  // N: nodes k = 0..N
  double hint_window_m = 5.0;        // search window around the last s, each side
};

struct BodyPosition {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct TrackedPoses {
  BodyPosition tractor;  // rear-axle centre
  double tractor_heading_rad = 0.0;
  BodyPosition trailer;  // trailer centre
};

// The paper's target: lookahead_m ahead of the closest point to the front axle.
PathPoint lookahead_target(const Path& path, const ClosestPoint& front_axle_closest, double lookahead_m) noexcept;
// The trailer's target: advance_m (L_t + lookahead_m) ahead of its closest point.
PathPoint trailer_lookahead_target(const Path& path, const ClosestPoint& trailer_closest, double advance_m) noexcept;

// Preview of one body: out[k] = path.at(s0 + speed * k * dt), k = 0..out.size()-1.
void preview_points(const Path& path, double s0_m, double speed_mps, double node_dt_s,
                    std::span<PathPoint> out) noexcept;

// Why `config` cannot run, naming the setting (empty when it can): horizon >= 1, node_dt_s > 0,
// lookahead_m >= 0, tractor_wheelbase_m > 0, hint_window_m > 0, all finite.
std::string validate(const ReferenceConfig& config);

class TrackingReference {
 public:
  // nullptr and `error` (validate's message) on a configuration that cannot run. `path` must
  // outlive the reference.
  static std::unique_ptr<TrackingReference> create(const Path& path, const ReferenceConfig& config,
                                                   std::string& error);

  // Fills tractor_out and trailer_out (each horizon + 1 points) for the current poses.
  ReferenceStatus update(const TrackedPoses& poses, double speed_mps, std::span<PathPoint> tractor_out,
                         std::span<PathPoint> trailer_out) noexcept;
  void reset() noexcept { have_hint_ = false; }

  // Closest points found by the last successful update (front axle in lookahead mode).
  const ClosestPoint& tractor_closest() const noexcept { return tractor_closest_; }
  const ClosestPoint& trailer_closest() const noexcept { return trailer_closest_; }
  const ReferenceConfig& config() const noexcept { return config_; }

 private:
  TrackingReference(const Path& path, const ReferenceConfig& config) : path_(path), config_(config) {}
  ClosestPoint find(const BodyPosition& position, double hint_s_m) const noexcept;

  const Path& path_;
  ReferenceConfig config_;
  bool have_hint_ = false;
  ClosestPoint tractor_closest_;
  ClosestPoint trailer_closest_;
};

}  // namespace hitch::reference
