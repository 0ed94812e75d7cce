// BM_NmheRti: one estimator update (one real-time iteration of the moving-horizon estimator)
// on a simulated drive along an arc with every sensor present. Each update is timed alone so
// that the median and the 99th percentile are reported (counters median_us, p99_us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "components/nmhe/moving_horizon_estimator.hpp"
#include "components/nmhe/test/tractor_trailer_sim.hpp"

namespace {

using hitch::nmhe::MeasurementFrame;
using hitch::nmhe::MovingHorizonEstimator;
using hitch::nmhe::NmheSettings;

constexpr int kWarmupTicks = 200;
constexpr int kTimedTicks = 3000;

const std::vector<MeasurementFrame>& drive_frames(double interval_s) {
  static const std::vector<MeasurementFrame> frames = [interval_s] {
    hitch::nmhe::testing::TractorTrailerSim sim(hitch::nmhe::testing::TrueSlips{}, 11);
    std::vector<MeasurementFrame> out;
    out.reserve(kWarmupTicks + kTimedTicks);
    for (int i = 0; i < kWarmupTicks + kTimedTicks; ++i) {
      sim.advance(interval_s, 0.2, 0.1, 1.0);
      out.push_back(sim.measure());
    }
    return out;
  }();
  return frames;
}

double percentile(std::vector<double> samples, double fraction) {
  const auto index = static_cast<std::size_t>(fraction * static_cast<double>(samples.size() - 1));
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(index), samples.end());
  return samples[index];
}

void BM_NmheRti(benchmark::State& state) {
  const NmheSettings settings;
  const std::vector<MeasurementFrame>& frames = drive_frames(settings.interval_s);
  std::string error;
  const auto owned = MovingHorizonEstimator::create(settings, hitch::model::VehicleGeometry{}, error);
  if (!owned) {
    state.SkipWithError(("default NMHE settings refused: " + error).c_str());
    return;
  }
  MovingHorizonEstimator& nmhe = *owned;
  double time_s = 0.0;
  std::size_t next = 0;
  for (; next < kWarmupTicks; ++next) {
    time_s += settings.interval_s;
    nmhe.update(frames[next], time_s);
  }
  std::vector<double> samples_us;
  samples_us.reserve(kTimedTicks);
  for (auto _ : state) {
    time_s += settings.interval_s;
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(nmhe.update(frames[next], time_s));
    const auto stop = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(stop - start).count();
    state.SetIterationTime(seconds);
    samples_us.push_back(seconds * 1e6);
    ++next;
  }
  state.counters["median_us"] = percentile(samples_us, 0.5);
  state.counters["p99_us"] = percentile(samples_us, 0.99);
  state.counters["status_ok"] = nmhe.estimate().status == hitch::nmhe::NmheStatus::kOk ? 1.0 : 0.0;
}

BENCHMARK(BM_NmheRti)->UseManualTime()->Iterations(kTimedTicks)->Unit(benchmark::kMicrosecond);

}  // namespace
