// `hitch distributed trailer|tractor`: the cooperative tractor (cDiNMPC) and independent
// trailer (iDiNMPC) controllers as two processes exchanging plans over DDS
// (app/distributed/, docs/distributed.md).
//   hitch distributed trailer [--dds FILE]   the trailer process, until SIGTERM/SIGINT
//   hitch distributed tractor [--dds FILE] [--samples N] [--period-s S] [--report FILE]
//       the paper path single-process, then two-process (spawning the trailer process unless
//       --external-trailer), printing the latency figures and writing them as JSON. SIGINT or
//       SIGTERM ends it before its next sample (or while it waits for the trailer): the trailer
//       process is stopped, the figures of the samples so far are printed and written with
//       "interrupted": true, and it exits 130 / 143.
#include <fmt/core.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/distributed/child_process.hpp"
#include "app/distributed/comparison.hpp"
#include "app/distributed/trailer_process.hpp"
#include "contracts/path/paper_path.hpp"
#include "tools/hitch/command_registry.hpp"
#include "tools/hitch/stop_signals.hpp"

namespace {

namespace dist = hitch::distributed;

struct LinkArguments {
  std::string dds;
  int domain_id = -1;
  std::string partition;
};

struct TractorArguments {
  LinkArguments link;
  unsigned samples = 900;
  double period_s = 0.2;
  double deadline_s = 0.2;
  double speed_mps = 0.8;
  double poll_us = 20.0;
  bool external_trailer = false;
  int fifo_priority = 0;
  std::string report;
};

void add_link_options(CLI::App& sub, LinkArguments& link) {
  sub.add_option("--dds", link.dds, "Deployment file: its dds domain, partition and distributed.* bindings");
  sub.add_option("--domain", link.domain_id, "DDS domain id (overrides the file)")->check(CLI::Range(0, 230));
  sub.add_option("--partition", link.partition, "DDS partition (overrides the file)");
}

std::optional<dist::LinkSettings> link_settings(const LinkArguments& args, std::string& error) {
  dist::LinkSettings settings;
  if (!args.dds.empty()) {
    auto loaded = dist::load_link_settings(args.dds, error);
    if (!loaded) return std::nullopt;
    settings = *loaded;
  }
  if (args.domain_id >= 0) settings.domain_id = static_cast<std::uint32_t>(args.domain_id);
  if (!args.partition.empty()) settings.partition = args.partition;
  return settings;
}

struct TrailerArguments {
  LinkArguments link;
  double poll_us = 20.0;
  int fifo_priority = 0;
};

int run_trailer(const TrailerArguments& trailer_args) {
  const LinkArguments& args = trailer_args.link;
  std::string error;
  const auto settings = link_settings(args, error);
  if (!settings) {
    fmt::print(stderr, "hitch distributed trailer: {}\n", error);
    return 2;
  }
  hitch::cli::install_stop_signals();
  dist::TrailerProcessOptions options;
  options.link = *settings;
  options.poll_ns = static_cast<std::int64_t>(trailer_args.poll_us * 1e3);
  options.fifo_priority = trailer_args.fifo_priority;
  const auto result = dist::run_trailer_process(options, hitch::cli::stop_requested());
  for (const auto& warning : result.warnings) fmt::print(stderr, "hitch distributed trailer: {}\n", warning);
  if (!result.error.empty()) {
    fmt::print(stderr, "hitch distributed trailer: {}\n", result.error);
    return 2;
  }
  fmt::print("hitch distributed trailer: answered {}, refused {}, superseded {}, queue full {}\n", result.answered,
             result.refused, result.skipped, result.queue_full);
  std::fflush(stdout);
  return hitch::cli::exit_code_after_signals(0);
}

nlohmann::json to_json(const hitch::demo::TimingSummary& t) {
  return {{"median_us", t.median_us}, {"p99_us", t.p99_us}, {"max_us", t.max_us}, {"samples", t.samples}};
}

void print_row(const char* what, const hitch::demo::TimingSummary& t) {
  fmt::print("  {:<50} {:>9.1f} {:>9.1f} {:>9.1f} {:>7}\n", what, t.median_us, t.p99_us, t.max_us, t.samples);
}

int run_tractor(const TractorArguments& args) {
  hitch::cli::install_stop_signals();
  std::string error;
  const auto settings = link_settings(args.link, error);
  if (!settings) {
    fmt::print(stderr, "hitch distributed tractor: {}\n", error);
    return 2;
  }
  auto link = dist::open_tractor_link(*settings, error);
  if (!link) {
    fmt::print(stderr, "hitch distributed tractor: {}\n", error);
    return 2;
  }
  std::unique_ptr<dist::ChildProcess> trailer;
  if (!args.external_trailer) {
    std::vector<std::string> child_args{"distributed", "trailer", "--domain", std::to_string(settings->domain_id),
                                        "--partition", settings->partition, "--poll-us", fmt::format("{}", args.poll_us),
                                        "--fifo-priority", std::to_string(args.fifo_priority)};
    if (!args.link.dds.empty()) child_args.insert(child_args.begin() + 2, {"--dds", args.link.dds});
    trailer = std::make_unique<dist::ChildProcess>("/proc/self/exe", child_args);
    if (!trailer->started()) {
      fmt::print(stderr, "hitch distributed tractor: could not start the trailer process\n");
      return 2;
    }
  }
  if (args.fifo_priority > 0) {
    auto warnings = link->set_bridge_fifo_priority(std::max(1, args.fifo_priority - 10));
    if (std::string refused = dist::use_fifo_priority(args.fifo_priority); !refused.empty()) warnings.push_back(refused);
    for (const auto& warning : warnings) fmt::print(stderr, "hitch distributed tractor: {}\n", warning);
  }
  dist::ComparisonOptions options;
  options.loop.speed_mps = args.speed_mps;
  options.samples = args.samples;
  options.period_ns = static_cast<std::int64_t>(args.period_s * 1e9);
  options.exchange.deadline_ns = static_cast<std::int64_t>(args.deadline_s * 1e9);
  options.exchange.poll_ns = static_cast<std::int64_t>(args.poll_us * 1e3);
  options.stop = &hitch::cli::stop_requested();
  const hitch::reference::Path path = hitch::reference::paper_path();
  fmt::print("hitch distributed tractor: paper path at {:.2f} m/s, up to {} samples, one per {:.3f} s, deadline {:.3f} s, "
             "domain {} partition {}, trailer {}, {}\n",
             args.speed_mps, args.samples, args.period_s, args.deadline_s, settings->domain_id, settings->partition,
             args.external_trailer ? "external" : "spawned",
             args.fifo_priority > 0 ? fmt::format("SCHED_FIFO {} (bridges {})", args.fifo_priority, std::max(1, args.fifo_priority - 10))
                                    : std::string("normal priority"));
  std::fflush(stdout);
  const dist::ComparisonReport r = dist::run_comparison(path, options, *link);
  if (trailer) trailer->signal_and_wait(SIGTERM);
  if (!r.error.empty()) {
    fmt::print(stderr, "hitch distributed tractor: {}\n", r.error);
    return hitch::cli::exit_code_after_signals(1);
  }
  if (r.interrupted) fmt::print("interrupted by a signal: the figures are of the samples so far\n");
  fmt::print("samples: single-process {}, two-process {}; trailer plans on time {}, missed {}, taken late {}, "
             "rejected {}\n",
             r.single_samples, r.distributed_samples, r.counts.on_time, r.counts.missed, r.counts.late_taken,
             r.counts.rejected);
  fmt::print("steering bit-identical to the single-process set: {} of {} samples{}\n", r.identical_samples,
             std::min(r.single_samples, r.distributed_samples),
             r.first_difference < 0 ? std::string() : fmt::format(" (first difference at sample {})", r.first_difference));
  fmt::print("\n  {:<50} {:>9} {:>9} {:>9} {:>7}\n", "latency [us]", "median", "p99", "max", "samples");
  print_row("single-process sample (both solves)", r.single_sample);
  print_row("two-process sample (inputs ready -> both angles)", r.distributed_sample);
  print_row("exchange (request ready -> trailer plan back)", r.exchange);
  print_row("trailer solve in its process", r.trailer_solve);
  print_row("added by distribution (exchange - trailer solve)", r.added);
  print_row("single-process trailer solve (for reference)", r.single_trailer_solve);
  fmt::print("two-process minus single-process sample: median {:+.1f} us, p99 {:+.1f} us\n",
             r.distributed_sample.median_us - r.single_sample.median_us, r.distributed_sample.p99_us - r.single_sample.p99_us);
  if (!args.report.empty()) {
    const nlohmann::json report = {
        {"interrupted", r.interrupted},
        {"speed_mps", args.speed_mps}, {"period_s", args.period_s}, {"deadline_s", args.deadline_s},
        {"single_samples", r.single_samples}, {"distributed_samples", r.distributed_samples},
        {"identical_samples", r.identical_samples}, {"first_difference", r.first_difference},
        {"on_time", r.counts.on_time}, {"missed", r.counts.missed}, {"late_taken", r.counts.late_taken},
        {"rejected", r.counts.rejected},
        {"single_sample", to_json(r.single_sample)}, {"distributed_sample", to_json(r.distributed_sample)},
        {"exchange", to_json(r.exchange)}, {"trailer_solve", to_json(r.trailer_solve)}, {"added", to_json(r.added)},
        {"single_trailer_solve", to_json(r.single_trailer_solve)}};
    std::ofstream out(args.report);
    out << report.dump(2) << "\n";
    if (!out) {
      fmt::print(stderr, "hitch distributed tractor: cannot write {}\n", args.report);
      return hitch::cli::exit_code_after_signals(1);
    }
  }
  return hitch::cli::exit_code_after_signals(r.counts.missed == 0 && r.first_difference < 0 ? 0 : 1);
}

const bool registered = hitch::cli::register_command(
    "distributed", "The cooperative tractor and trailer NMPCs as two processes over DDS, and their latency",
    [](CLI::App& sub) {
      sub.require_subcommand(1);
      auto trailer_args = std::make_shared<TrailerArguments>();
      CLI::App* trailer = sub.add_subcommand("trailer", "Run the trailer process (iDiNMPC) until SIGTERM");
      add_link_options(*trailer, trailer_args->link);
      trailer->add_option("--poll-us", trailer_args->poll_us, "How often the loop looks for a request [us]")->capture_default_str();
      trailer->add_option("--fifo-priority", trailer_args->fifo_priority, "> 0: SCHED_FIFO for the loop, 10 below for the bridge")
          ->check(CLI::Range(0, 99));
      trailer->callback([trailer_args] { hitch::cli::set_exit_code(run_trailer(*trailer_args)); });

      auto args = std::make_shared<TractorArguments>();
      CLI::App* tractor = sub.add_subcommand("tractor", "Drive the paper path single- and two-process, report latency");
      add_link_options(*tractor, args->link);
      tractor->add_option("--samples", args->samples, "Samples per variant (fewer if the path ends)")->capture_default_str();
      tractor->add_option("--period-s", args->period_s, "One sample per period; 0 back to back")->capture_default_str();
      tractor->add_option("--deadline-s", args->deadline_s, "Wait for the trailer's plan this long")->capture_default_str();
      tractor->add_option("--speed-mps", args->speed_mps, "Planned speed [m/s]")->capture_default_str();
      tractor->add_option("--poll-us", args->poll_us, "How often both sides look at their queue [us]")->capture_default_str();
      tractor->add_option("--fifo-priority", args->fifo_priority, "> 0: SCHED_FIFO for both loops, 10 below for the bridges")
          ->check(CLI::Range(0, 99));
      tractor->add_flag("--external-trailer", args->external_trailer, "Expect a trailer process instead of spawning one");
      tractor->add_option("--report", args->report, "Write the figures as JSON");
      tractor->callback([args] { hitch::cli::set_exit_code(run_tractor(*args)); });
    });

}  // namespace
