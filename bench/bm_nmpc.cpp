// Real-time iteration of the paper's four NMPC problems (components/nmpc/) in a steady closed
// loop on the nominal model where input bounds keep being active: a straight road whose lane
// jumps 1.5 m sideways (alternately left and right) each time the tractor has travelled 5 m,
// about every 5.6 s. Every node's reference, for both bodies, is the lane at the tractor's
// current position, so each jump reaches the controller at once, as a re-plan or a lateral
// disturbance would, and the steering saturates while the vehicle crosses over. The loop
// starts 1 m and 20 deg off the road; its first kWarmupSamples samples (the cold start and the
// recovery from it) run untimed, after which the loop never restarts.
//   BM_<Problem>Rti          one complete sample: preparation + feedback
//   BM_<Problem>RtiFeedback  the feedback phase alone
// The time is manual (only the controller's calls; the plant and the references are not
// timed). Counters: p50_us, p99_us and max_us over every timed sample of the run; saturated,
// the fraction of samples whose first input sits on a bound; ipm_iterations, the mean number
// of IPM iterations per sample in the timed part (prepare's QP plus feedback's re-solve).
// BM_FixedWorkReference times a fixed arithmetic loop of about the length of one sample: its
// p99 / p50 is what this machine alone does to the tail of a sample of that length.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "bench/lane_change_road.hpp"
#include "components/nmpc/decentralized_nmpc.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "components/nmpc/test/nmpc_scenario.hpp"

namespace {

using hitch::nmpc::CentralizedNmpc;
using hitch::nmpc::CooperativeTractorNmpc;
using hitch::nmpc::DecentralizedNmpc;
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

bool on_bound(double steering_rad, double limit_rad) { return std::abs(steering_rad) >= limit_rad - 1e-6; }

struct Sample {
  double time_s = 0.0;
  bool saturated = false;
  int ipm_iterations = 0;
};

// Per-sample times, for the percentiles Google Benchmark does not report.
class SampleTimes {
 public:
  explicit SampleTimes(benchmark::State& state) : state_(state) { times_.reserve(1 << 20); }
  void add(const Sample& sample) {
    state_.SetIterationTime(sample.time_s);
    if (times_.size() < times_.capacity()) times_.push_back(sample.time_s);
    saturated_ += sample.saturated ? 1 : 0;
    iterations_ += sample.ipm_iterations;
    ++count_;
  }
  ~SampleTimes() {
    if (times_.empty()) return;
    std::sort(times_.begin(), times_.end());
    const auto at = [&](double q) { return 1e6 * times_[static_cast<std::size_t>(q * static_cast<double>(times_.size() - 1))]; };
    state_.counters["p50_us"] = at(0.50);
    state_.counters["p99_us"] = at(0.99);
    state_.counters["max_us"] = 1e6 * times_.back();
    state_.counters["saturated"] = static_cast<double>(saturated_) / static_cast<double>(count_);
    state_.counters["ipm_iterations"] = static_cast<double>(iterations_) / static_cast<double>(count_);
  }

 private:
  benchmark::State& state_;
  std::vector<double> times_;
  long saturated_ = 0;
  long iterations_ = 0;
  long count_ = 0;
};

int prepared_iterations(const CentralizedNmpc& c) { return c.solver().last_qp_solution().iterations; }
int prepared_iterations(DecentralizedNmpc& c) {
  return c.tractor().solver().last_qp_solution().iterations + c.trailer().solver().last_qp_solution().iterations;
}
int feedback_iterations(const hitch::ocp::RtiFeedback<2>& f) { return f.qp_iterations; }
int feedback_iterations(const hitch::nmpc::DecentralizedFeedback& f) {
  return f.tractor.qp_iterations + f.trailer.qp_iterations;
}

// One controller closing the loop alone (centralized, or the decentralized pair, which has the
// same calls). sample() advances the plant and returns the timed part.
template <class Controller>
class SingleControllerLoop {
 public:
  SingleControllerLoop() : controller_(hitch::bench::default_controller<Controller>()), plant_(0.2) {
    set_lane_references(*controller_, x_);
    controller_->set_measured_steering(measured_);
    controller_->reset(x_);
    for (int i = 0; i < kWarmupSamples; ++i) sample(false);
  }

  Sample sample(bool feedback_only) {
    set_lane_references(*controller_, x_);
    controller_->set_measured_steering(measured_);
    const auto t0 = Clock::now();
    controller_->prepare(SolveBudget{});
    const auto t1 = Clock::now();
    const int prepare_iterations = prepared_iterations(*controller_);  // feedback overwrites it (a load: timed)
    const auto feedback = controller_->feedback(x_, SolveBudget{});
    const auto t2 = Clock::now();
    const auto& config = controller_->config();
    Sample s;
    s.saturated = on_bound(feedback.input(0), config.tractor_steer_limit_rad) ||
                  on_bound(feedback.input(1), config.trailer_steer_limit_rad);
    s.time_s = feedback_only ? seconds(t1, t2) : seconds(t0, t2);
    s.ipm_iterations = feedback_iterations(feedback) + (feedback_only ? 0 : prepare_iterations);
    measured_ = {feedback.input(0), feedback.input(1)};
    x_ = plant_.step(x_, feedback.input(0), feedback.input(1));
    return s;
  }

 private:
  std::unique_ptr<Controller> controller_;
  NominalPlant plant_;
  FullState x_ = offset_start();
  MeasuredSteering measured_{};
};
using CentralizedLoop = SingleControllerLoop<CentralizedNmpc>;
using DecentralizedLoop = SingleControllerLoop<DecentralizedNmpc>;

// The distributed pair (cooperative tractor, eq. 8; independent trailer, eq. 10), each holding
// the other's plan of the previous sample. Only the selected controller is timed.
class DistributedLoop {
 public:
  enum class Timed { kTractor, kTrailer };

  DistributedLoop()
      : tractor_(hitch::bench::default_controller<CooperativeTractorNmpc>()),
        trailer_(hitch::bench::default_controller<IndependentTrailerNmpc>()),
        plant_(0.2) {
    set_lane_references(*tractor_, x_);
    set_lane_references(*trailer_, x_);
    tractor_->reset(x_);
    trailer_->set_partner_plan(tractor_->plan());
    trailer_->reset(x_.tail<3>());
    for (int i = 0; i < kWarmupSamples; ++i) sample(Timed::kTractor, false);
  }

  Sample sample(Timed timed, bool feedback_only) {
    set_lane_references(*tractor_, x_);
    set_lane_references(*trailer_, x_);
    tractor_->set_measured_steering(measured_);
    trailer_->set_measured_steering(measured_);
    tractor_->set_partner_plan(trailer_->plan(), 1);
    trailer_->set_partner_plan(tractor_->plan(), 1);
    const auto t0 = Clock::now();
    tractor_->prepare(SolveBudget{});
    const auto t1 = Clock::now();
    const int tractor_prepare_iterations = tractor_->solver().last_qp_solution().iterations;
    const auto u1 = tractor_->feedback(x_, SolveBudget{});
    const auto t2 = Clock::now();
    trailer_->prepare(SolveBudget{});
    const auto t3 = Clock::now();
    const int trailer_prepare_iterations = trailer_->solver().last_qp_solution().iterations;
    const auto u2 = trailer_->feedback(x_.tail<3>(), SolveBudget{});
    const auto t4 = Clock::now();
    const auto& config = tractor_->config();
    measured_ = {u1.input(0), u2.input(0)};
    x_ = plant_.step(x_, u1.input(0), u2.input(0));
    Sample s;
    if (timed == Timed::kTractor) {
      s.saturated = on_bound(u1.input(0), config.tractor_steer_limit_rad);
      s.time_s = feedback_only ? seconds(t1, t2) : seconds(t0, t2);
      s.ipm_iterations = u1.qp_iterations + (feedback_only ? 0 : tractor_prepare_iterations);
    } else {
      s.saturated = on_bound(u2.input(0), config.trailer_steer_limit_rad);
      s.time_s = feedback_only ? seconds(t3, t4) : seconds(t2, t4);
      s.ipm_iterations = u2.qp_iterations + (feedback_only ? 0 : trailer_prepare_iterations);
    }
    return s;
  }

 private:
  std::unique_ptr<CooperativeTractorNmpc> tractor_;
  std::unique_ptr<IndependentTrailerNmpc> trailer_;
  NominalPlant plant_;
  FullState x_ = offset_start();
  MeasuredSteering measured_{};
};

template <class Loop, class SampleFn>
void run(benchmark::State& state, SampleFn sample) {
  Loop loop;
  SampleTimes times(state);
  for (auto _ : state) times.add(sample(loop));
}

void BM_CentralizedNmpcRti(benchmark::State& state) {
  run<CentralizedLoop>(state, [](CentralizedLoop& l) { return l.sample(false); });
}
void BM_CentralizedNmpcRtiFeedback(benchmark::State& state) {
  run<CentralizedLoop>(state, [](CentralizedLoop& l) { return l.sample(true); });
}
void BM_CooperativeTractorRti(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l) { return l.sample(DistributedLoop::Timed::kTractor, false); });
}
void BM_CooperativeTractorRtiFeedback(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l) { return l.sample(DistributedLoop::Timed::kTractor, true); });
}
void BM_IndependentTrailerRti(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l) { return l.sample(DistributedLoop::Timed::kTrailer, false); });
}
void BM_IndependentTrailerRtiFeedback(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l) { return l.sample(DistributedLoop::Timed::kTrailer, true); });
}
void BM_DecentralizedRti(benchmark::State& state) {
  run<DecentralizedLoop>(state, [](DecentralizedLoop& l) { return l.sample(false); });
}
void BM_DecentralizedRtiFeedback(benchmark::State& state) {
  run<DecentralizedLoop>(state, [](DecentralizedLoop& l) { return l.sample(true); });
}

// The same arithmetic every iteration (a dependent multiply-add chain, range(0) links long):
// any spread of its times is the machine's (interrupts, the hypervisor), not the code's.
void BM_FixedWorkReference(benchmark::State& state) {
  const auto links = state.range(0);
  SampleTimes times(state);
  double a = 1.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    double b = 0.0;
    for (long i = 0; i < links; ++i) b = std::fma(a, b, 1.0) * 0.5;
    benchmark::DoNotOptimize(b);
    const auto t1 = Clock::now();
    a = b > 0.0 ? 1.0 : 0.5;  // stays 1.0; keeps the chain from being hoisted
    times.add(Sample{seconds(t0, t1), false, 0});
  }
}

}  // namespace

BENCHMARK(BM_CentralizedNmpcRti)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CentralizedNmpcRtiFeedback)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CooperativeTractorRti)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CooperativeTractorRtiFeedback)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IndependentTrailerRti)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IndependentTrailerRtiFeedback)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecentralizedRti)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecentralizedRtiFeedback)->UseManualTime()->Unit(benchmark::kMicrosecond);
// About 2, 8 and 17 us of work on the development VM's EPYC.
BENCHMARK(BM_FixedWorkReference)->Arg(1000)->Arg(4000)->Arg(8000)->UseManualTime()->Unit(benchmark::kMicrosecond);
