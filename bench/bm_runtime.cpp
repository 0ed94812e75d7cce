// Runtime benchmarks: the scheduler's own cost per base tick, with ten trivial components.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "framework/runtime/builtin_components.hpp"
#include "framework/runtime/chain_deployment.hpp"
#include "framework/runtime/runtime.hpp"

namespace {

std::unique_ptr<hitch::rt::Runtime> make_chain(bool monotonic) {
  const auto parsed = hitch::rt::parse_deployment(hitch::rt::chain_deployment_yaml(10, 1000, monotonic), "bench");
  hitch::rt::ComponentRegistry registry;
  hitch::rt::register_builtin_components(registry);
  auto built = hitch::rt::Runtime::build(*parsed.deployment, registry);
  if (!built.runtime || !built.runtime->activate()) {
    std::fprintf(stderr, "%s", hitch::config::join_errors(built.errors).c_str());
    std::abort();
  }
  return std::move(built.runtime);
}

// One lockstep tick: latch, step, commit, health and watchdog for ten components in data-flow
// order (a source and nine relays), plus advancing the simulated clock.
void BM_SchedulerTick(benchmark::State& state) {
  auto runtime = make_chain(false);
  for (auto _ : state) {
    runtime->tick();
    runtime->simulated_clock().advance(runtime->base_period_ns());
  }
  benchmark::DoNotOptimize(runtime->stats().ticks);
}
BENCHMARK(BM_SchedulerTick);

// The same tick against the monotonic clock: adds the two clock reads per step that measure
// each component's execution time against its budget.
void BM_SchedulerTickMonotonicClock(benchmark::State& state) {
  auto runtime = make_chain(true);
  for (auto _ : state) runtime->tick();
  benchmark::DoNotOptimize(runtime->stats().ticks);
}
BENCHMARK(BM_SchedulerTickMonotonicClock);

}  // namespace
