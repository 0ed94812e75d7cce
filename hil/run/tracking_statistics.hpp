#pragma once
// Tracking-error statistics of one body (docs/hil-interface.md): mean, max and count of the
// Euclidean distance from the body's true reference point to the closest path point, split by
// the kind of segment holding that point.
#include <algorithm>
#include <cstddef>

#include "contracts/path/path.hpp"

namespace hitch::hil {

struct ErrorStatistics {
  double sum_m = 0.0;
  double max_m = 0.0;
  std::size_t samples = 0;

  void add(double error_m) noexcept {
    sum_m += error_m;
    max_m = std::max(max_m, error_m);
    ++samples;
  }
  double mean_m() const noexcept { return samples ? sum_m / static_cast<double>(samples) : 0.0; }
};

struct BodyTracking {
  ErrorStatistics straight;
  ErrorStatistics curve;
  ErrorStatistics all;

  void add(double error_m, reference::SegmentKind kind) noexcept {
    (kind == reference::SegmentKind::kStraight ? straight : curve).add(error_m);
    all.add(error_m);
  }
};

}  // namespace hitch::hil
