#include "app/demo/run_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::demo {

void ErrorStatistics::add(double error_m) noexcept {
  ++samples;
  sum_m_ += error_m;
  mean_m = sum_m_ / samples;
  max_m = std::max(max_m, error_m);
}

TimingSummary TimingSamples::summary() const {
  TimingSummary out;
  if (samples_us_.empty()) return out;
  std::vector<double> sorted = samples_us_;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const auto rank = [&](double fraction) {
    const auto r = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n)));
    return sorted[std::clamp<std::size_t>(r, 1, n) - 1];
  };
  out.median_us = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  out.p99_us = rank(0.99);
  out.max_us = sorted.back();
  out.samples = static_cast<int>(n);
  return out;
}

}  // namespace hitch::demo
