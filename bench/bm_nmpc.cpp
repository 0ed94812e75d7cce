// Real-time iteration of the paper's four NMPC problems (components/nmpc/) on a tracking
// problem with active input bounds: the vehicle starts 1 m off a straight line and 20 deg off
// its heading and the closed loop runs on the nominal model between iterations (a real RTI
// sequence, restarted every 25 samples = 5 s so that the bounds keep being active).
//   BM_<Problem>Rti          one complete sample: preparation + feedback
//   BM_<Problem>RtiFeedback  the feedback phase alone
// The time is manual (only the controller's calls; the plant and the references are not
// timed). Counters: p50_us, p99_us and max_us over every iteration of the run, and
// saturated, the fraction of samples whose first input sits on a bound.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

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
using hitch::nmpc::testing::FullState;
using hitch::nmpc::testing::NominalPlant;
using hitch::nmpc::testing::offset_start;
using hitch::nmpc::testing::set_line_references;
using hitch::ocp::SolveBudget;
using Clock = std::chrono::steady_clock;

constexpr int kSamplesPerRun = 25;

double seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

bool on_bound(double steering_rad, double limit_rad) { return std::abs(steering_rad) >= limit_rad - 1e-6; }

// Per-iteration times, for the percentiles Google Benchmark does not report.
class SampleTimes {
 public:
  explicit SampleTimes(benchmark::State& state) : state_(state) { times_.reserve(1 << 20); }
  void add(double time_s, bool saturated) {
    state_.SetIterationTime(time_s);
    if (times_.size() < times_.capacity()) times_.push_back(time_s);
    saturated_ += saturated ? 1 : 0;
  }
  ~SampleTimes() {
    if (times_.empty()) return;
    std::sort(times_.begin(), times_.end());
    const auto at = [&](double q) { return 1e6 * times_[static_cast<std::size_t>(q * (times_.size() - 1))]; };
    state_.counters["p50_us"] = at(0.50);
    state_.counters["p99_us"] = at(0.99);
    state_.counters["max_us"] = 1e6 * times_.back();
    state_.counters["saturated"] = static_cast<double>(saturated_) / static_cast<double>(times_.size());
  }

 private:
  benchmark::State& state_;
  std::vector<double> times_;
  std::size_t saturated_ = 0;
};

// One controller closing the loop alone (centralized, or the decentralized pair, which has the
// same calls). Returns the time of the timed part of a sample; advances the plant.
template <class Controller>
class SingleControllerLoop {
 public:
  SingleControllerLoop() : controller_(std::move(Controller::create(NmpcConfig{}).controller)), plant_(0.2) {}

  double sample(bool feedback_only, bool& saturated) {
    if (count_++ % kSamplesPerRun == 0) restart();
    set_line_references(*controller_, x_);
    controller_->set_measured_steering(measured_);
    const auto t0 = Clock::now();
    controller_->prepare(SolveBudget{});
    const auto t1 = Clock::now();
    const auto feedback = controller_->feedback(x_, SolveBudget{});
    const auto t2 = Clock::now();
    const auto& config = controller_->config();
    saturated = on_bound(feedback.input(0), config.tractor_steer_limit_rad) ||
                on_bound(feedback.input(1), config.trailer_steer_limit_rad);
    measured_ = {feedback.input(0), feedback.input(1)};
    x_ = plant_.step(x_, feedback.input(0), feedback.input(1));
    return feedback_only ? seconds(t1, t2) : seconds(t0, t2);
  }

 private:
  void restart() {
    x_ = offset_start();
    measured_ = {};
    set_line_references(*controller_, x_);
    controller_->set_measured_steering(measured_);
    controller_->reset(x_);
  }

  std::unique_ptr<Controller> controller_;
  NominalPlant plant_;
  FullState x_ = offset_start();
  MeasuredSteering measured_{};
  long count_ = 0;
};
using CentralizedLoop = SingleControllerLoop<CentralizedNmpc>;
using DecentralizedLoop = SingleControllerLoop<DecentralizedNmpc>;

// The distributed pair (cooperative tractor, eq. 8; independent trailer, eq. 10), each holding
// the other's plan of the previous sample. Only the selected controller is timed.
class DistributedLoop {
 public:
  enum class Timed { kTractor, kTrailer };

  DistributedLoop()
      : tractor_(std::move(CooperativeTractorNmpc::create(NmpcConfig{}).controller)),
        trailer_(std::move(IndependentTrailerNmpc::create(NmpcConfig{}).controller)),
        plant_(0.2) {}

  double sample(Timed timed, bool feedback_only, bool& saturated) {
    if (count_++ % kSamplesPerRun == 0) restart();
    set_line_references(*tractor_, x_);
    set_line_references(*trailer_, x_);
    tractor_->set_measured_steering(measured_);
    trailer_->set_measured_steering(measured_);
    tractor_->set_partner_plan(trailer_->plan(), 1);
    trailer_->set_partner_plan(tractor_->plan(), 1);
    const auto t0 = Clock::now();
    tractor_->prepare(SolveBudget{});
    const auto t1 = Clock::now();
    const auto u1 = tractor_->feedback(x_, SolveBudget{});
    const auto t2 = Clock::now();
    trailer_->prepare(SolveBudget{});
    const auto t3 = Clock::now();
    const auto u2 = trailer_->feedback(x_.tail<3>(), SolveBudget{});
    const auto t4 = Clock::now();
    const auto& config = tractor_->config();
    measured_ = {u1.input(0), u2.input(0)};
    x_ = plant_.step(x_, u1.input(0), u2.input(0));
    if (timed == Timed::kTractor) {
      saturated = on_bound(u1.input(0), config.tractor_steer_limit_rad);
      return feedback_only ? seconds(t1, t2) : seconds(t0, t2);
    }
    saturated = on_bound(u2.input(0), config.trailer_steer_limit_rad);
    return feedback_only ? seconds(t3, t4) : seconds(t2, t4);
  }

 private:
  void restart() {
    x_ = offset_start();
    measured_ = {};
    set_line_references(*tractor_, x_);
    set_line_references(*trailer_, x_);
    tractor_->reset(x_);
    trailer_->set_partner_plan(tractor_->plan());
    trailer_->reset(x_.tail<3>());
  }

  std::unique_ptr<CooperativeTractorNmpc> tractor_;
  std::unique_ptr<IndependentTrailerNmpc> trailer_;
  NominalPlant plant_;
  FullState x_ = offset_start();
  MeasuredSteering measured_{};
  long count_ = 0;
};

template <class Loop, class Sample>
void run(benchmark::State& state, Sample sample) {
  Loop loop;
  SampleTimes times(state);
  for (auto _ : state) {
    bool saturated = false;
    const double time_s = sample(loop, saturated);
    times.add(time_s, saturated);
  }
}

void BM_CentralizedNmpcRti(benchmark::State& state) {
  run<CentralizedLoop>(state, [](CentralizedLoop& l, bool& s) { return l.sample(false, s); });
}
void BM_CentralizedNmpcRtiFeedback(benchmark::State& state) {
  run<CentralizedLoop>(state, [](CentralizedLoop& l, bool& s) { return l.sample(true, s); });
}
void BM_CooperativeTractorRti(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l, bool& s) { return l.sample(DistributedLoop::Timed::kTractor, false, s); });
}
void BM_CooperativeTractorRtiFeedback(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l, bool& s) { return l.sample(DistributedLoop::Timed::kTractor, true, s); });
}
void BM_IndependentTrailerRti(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l, bool& s) { return l.sample(DistributedLoop::Timed::kTrailer, false, s); });
}
void BM_IndependentTrailerRtiFeedback(benchmark::State& state) {
  run<DistributedLoop>(state, [](DistributedLoop& l, bool& s) { return l.sample(DistributedLoop::Timed::kTrailer, true, s); });
}
void BM_DecentralizedRti(benchmark::State& state) {
  run<DecentralizedLoop>(state, [](DecentralizedLoop& l, bool& s) { return l.sample(false, s); });
}
void BM_DecentralizedRtiFeedback(benchmark::State& state) {
  run<DecentralizedLoop>(state, [](DecentralizedLoop& l, bool& s) { return l.sample(true, s); });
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
