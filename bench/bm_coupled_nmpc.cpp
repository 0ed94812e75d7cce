// Real-time iteration of the coupled cooperative tractor problem (CoupledTractorProblem,
// components/nmpc/coupled_tractor_problem.hpp: cDiNMPC on the model with the drawbar's reaction)
// in the loop of bm_nmpc.cpp: the nominal plant on a straight road whose lane jumps 1.5 m
// sideways every 5 m of travel, the loop starting 1 m and 20 deg off it, the first 50 samples
// untimed; the independent trailer (eq. 10) beside it, each holding the other's plan of the
// previous sample. Only the tractor is timed, so the figures compare with
// BM_CooperativeTractorRti / RtiFeedback (the same problem on eq. 1 alone).
//   BM_CoupledTractorRti          one complete sample: preparation + feedback
//   BM_CoupledTractorRtiFeedback  the feedback phase alone
// Counters: p50_us, p99_us and max_us over every timed sample; ipm_iterations per sample.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "bench/lane_change_road.hpp"
#include "components/nmpc/coupled_tractor_problem.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "components/nmpc/test/nmpc_scenario.hpp"

namespace {

using hitch::nmpc::CoupledTractorNmpc;
using hitch::nmpc::IndependentTrailerNmpc;
using hitch::nmpc::MeasuredSteering;
using hitch::nmpc::NmpcConfig;
using hitch::nmpc::NodeReference;
using hitch::nmpc::testing::FullState;
using hitch::nmpc::testing::NominalPlant;
using hitch::nmpc::testing::nominal_signals;
using hitch::nmpc::testing::offset_start;
using hitch::ocp::SolveBudget;
using hitch::bench::Clock;
using hitch::bench::kWarmupSamples;
using hitch::bench::seconds;
using hitch::bench::set_lane_references;


class CoupledLoop {
 public:
  CoupledLoop()
      : tractor_(hitch::bench::default_controller<CoupledTractorNmpc>()),
        trailer_(hitch::bench::default_controller<IndependentTrailerNmpc>()),
        plant_(0.2) {
    set_lane_references(*tractor_, x_);
    set_lane_references(*trailer_, x_);
    tractor_->reset(x_);
    trailer_->set_partner_plan(tractor_->plan());
    trailer_->reset(x_.tail<3>());
    for (int i = 0; i < kWarmupSamples; ++i) sample(false);
  }

  // The timed part's seconds and IPM iterations.
  std::pair<double, int> sample(bool feedback_only) {
    set_lane_references(*tractor_, x_);
    set_lane_references(*trailer_, x_);
    tractor_->set_measured_steering(measured_);
    trailer_->set_measured_steering(measured_);
    tractor_->set_partner_plan(trailer_->plan(), 1);
    trailer_->set_partner_plan(tractor_->plan(), 1);
    const auto t0 = Clock::now();
    tractor_->prepare(SolveBudget{});
    const auto t1 = Clock::now();
    const int prepare_iterations = tractor_->solver().last_qp_solution().iterations;
    const auto u1 = tractor_->feedback(x_, SolveBudget{});
    const auto t2 = Clock::now();
    trailer_->prepare(SolveBudget{});
    const auto u2 = trailer_->feedback(x_.tail<3>(), SolveBudget{});
    measured_ = {u1.input(0), u2.input(0)};
    x_ = plant_.step(x_, u1.input(0), u2.input(0));
    return {feedback_only ? seconds(t1, t2) : seconds(t0, t2),
            u1.qp_iterations + (feedback_only ? 0 : prepare_iterations)};
  }

 private:
  std::unique_ptr<CoupledTractorNmpc> tractor_;
  std::unique_ptr<IndependentTrailerNmpc> trailer_;
  NominalPlant plant_;
  FullState x_ = offset_start();
  MeasuredSteering measured_{};
};

void run(benchmark::State& state, bool feedback_only) {
  CoupledLoop loop;
  std::vector<double> times;
  times.reserve(1 << 20);
  long iterations = 0;
  for (auto _ : state) {
    const auto [time_s, ipm] = loop.sample(feedback_only);
    state.SetIterationTime(time_s);
    if (times.size() < times.capacity()) times.push_back(time_s);
    iterations += ipm;
  }
  if (times.empty()) return;
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) { return 1e6 * times[static_cast<std::size_t>(q * static_cast<double>(times.size() - 1))]; };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = 1e6 * times.back();
  state.counters["ipm_iterations"] = static_cast<double>(iterations) / static_cast<double>(times.size());
}

void BM_CoupledTractorRti(benchmark::State& state) { run(state, false); }
void BM_CoupledTractorRtiFeedback(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(BM_CoupledTractorRti)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CoupledTractorRtiFeedback)->UseManualTime()->Unit(benchmark::kMicrosecond);
