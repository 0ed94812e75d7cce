// `hitch rt-jitter`: runs a rate group of trivial components in real time and prints the
// cyclic thread's wake-up lateness (how long after its absolute tick time it woke).
#include <fmt/core.h>

#include <cstdint>
#include <memory>
#include <string>

#include "framework/runtime/builtin_components.hpp"
#include "framework/runtime/chain_deployment.hpp"
#include "framework/runtime/runtime.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

struct JitterOptions {
  double rate_hz = 100;
  double seconds = 10;
  int priority = 80;
  int cpu = -1;
  bool lock_memory = true;
  std::size_t components = 10;
};

int run_jitter(const JitterOptions& options) {
  const hitch::rt::RealtimeSettings settings{options.priority, options.cpu, options.lock_memory};
  const auto parsed = hitch::rt::parse_deployment(
      hitch::rt::chain_deployment_yaml(options.components, options.rate_hz, true, settings), "rt-jitter");
  if (!parsed.deployment) {
    fmt::print(stderr, "{}", hitch::config::join_errors(parsed.errors));
    return 2;
  }
  hitch::rt::ComponentRegistry registry;
  hitch::rt::register_builtin_components(registry);
  auto built = hitch::rt::Runtime::build(*parsed.deployment, registry);
  if (!built.runtime || !built.runtime->activate()) {
    fmt::print(stderr, "{}", hitch::config::join_errors(built.errors));
    return 2;
  }
  auto& runtime = *built.runtime;
  const auto expected_ticks = static_cast<std::size_t>(options.rate_hz * options.seconds + 1);
  hitch::rt::LatenessStats lateness(expected_ticks);
  for (const auto& warning : runtime.run_realtime(options.seconds, &lateness)) {
    fmt::print(stderr, "warning: {}\n", warning);
  }
  const auto stats = runtime.stats();
  fmt::print("rt-jitter: {} Hz, {} s, {} components, SCHED_FIFO priority {}, cpu {}, mlockall {}\n",
             options.rate_hz, options.seconds, options.components, options.priority, options.cpu,
             options.lock_memory ? "on" : "off");
  fmt::print("ticks {}  late ticks (> 1 period) {}  longest tick {:.1f} us\n", stats.ticks, stats.late_ticks,
             static_cast<double>(stats.max_tick_ns) * 1e-3);
  fmt::print("wake-up lateness  p50 {:.1f} us  p99 {:.1f} us  max {:.1f} us\n",
             static_cast<double>(lateness.percentile_ns(50)) * 1e-3,
             static_cast<double>(lateness.percentile_ns(99)) * 1e-3, static_cast<double>(lateness.max_ns()) * 1e-3);
  return 0;
}

const bool registered = hitch::cli::register_command(
    "rt-jitter", "Measure the wake-up lateness of a real-time rate group (p50 / p99 / max)", [](CLI::App& sub) {
      auto options = std::make_shared<JitterOptions>();
      sub.add_option("--rate-hz", options->rate_hz, "Base tick rate")->check(CLI::Range(1.0, 10000.0));
      sub.add_option("--seconds", options->seconds, "How long to run")->check(CLI::Range(0.01, 3600.0));
      sub.add_option("--priority", options->priority, "SCHED_FIFO priority (0: leave the policy)")
          ->check(CLI::Range(0, 99));
      sub.add_option("--cpu", options->cpu, "Pin the cyclic thread to this CPU (-1: no pinning)");
      sub.add_option("--components", options->components, "Trivial components in the rate group")
          ->check(CLI::Range(1, 1000));
      sub.add_flag("!--no-lock-memory", options->lock_memory, "Do not mlockall");
      sub.callback([options] { hitch::cli::set_exit_code(run_jitter(*options)); });
    });

}  // namespace
