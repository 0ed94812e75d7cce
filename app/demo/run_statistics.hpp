#pragma once
// What the demo reports: tracking errors per body and segment kind, solver times per controller.
#include <cstddef>
#include <vector>

namespace hitch::demo {

struct ErrorStatistics {
  double mean_m = 0.0;
  double max_m = 0.0;
  int samples = 0;

  void add(double error_m) noexcept;

 private:
  double sum_m_ = 0.0;
};

struct BodyTracking {
  ErrorStatistics straight;
  ErrorStatistics curve;
  ErrorStatistics all;
};

struct TimingSummary {
  double median_us = 0.0;
  double p99_us = 0.0;   // nearest-rank 99th percentile
  double max_us = 0.0;
  int samples = 0;
};

// Collects one duration per sample into storage reserved up front (no allocation while the
// loop runs, up to the reserved count); summarised once at the end.
class TimingSamples {
 public:
  explicit TimingSamples(std::size_t capacity) { samples_us_.reserve(capacity); }
  void add(double duration_us) {
    if (samples_us_.size() < samples_us_.capacity()) samples_us_.push_back(duration_us);
  }
  TimingSummary summary() const;

 private:
  std::vector<double> samples_us_;
};

}  // namespace hitch::demo
