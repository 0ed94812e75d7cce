#include "app/distributed/comparison.hpp"

namespace hitch::distributed {
namespace {

double us(std::int64_t ns) { return 1e-3 * static_cast<double>(ns); }

}  // namespace

ComparisonReport run_comparison(const reference::Path& path, const ComparisonOptions& options, TractorLink& link) {
  ComparisonReport report;
  auto set = control_stack::ControllerSet::create(control_stack::ControllerSetKind::kCooperative, options.loop.nmpc,
                                                  report.error);
  if (!set) return report;
  auto side = TractorSide::create(options.loop.nmpc, report.error);
  if (!side) return report;

  std::vector<LoopSample> single;
  {
    SingleProcessSet controller(std::move(set));
    const auto loop = PaperLoop::create(path, options.loop, report.error);
    if (!loop) return report;
    report.interrupted = !run_samples(*loop, controller, options.samples, options.period_ns, single, options.stop);
  }
  report.single_samples = static_cast<std::uint32_t>(single.size());

  const WallClock clock;
  const std::int64_t give_up_ns = clock.now_ns() + options.match_timeout_ns;
  while (!report.interrupted && !link.peer_matched()) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      report.interrupted = true;
      break;
    }
    if (clock.now_ns() > give_up_ns) {
      report.error = "no trailer process matched within " + std::to_string(options.match_timeout_ns / 1'000'000'000) + " s";
      return report;
    }
    clock.sleep_until(clock.now_ns() + 5'000'000);
  }
  use_fine_timer_slack();
  std::vector<LoopSample> distributed;
  DistributedTractor controller(*side, link, options.exchange);
  if (!report.interrupted) {
    const auto loop = PaperLoop::create(path, options.loop, report.error);
    if (!loop) return report;
    report.interrupted = !run_samples(*loop, controller, options.samples, options.period_ns, distributed, options.stop);
  }
  report.counts = controller.counts();
  report.distributed_samples = static_cast<std::uint32_t>(distributed.size());

  // Each variant's figures over its own samples (fewer of one only when a signal or a failure
  // cut it short); the steering compared sample by sample over the samples both took.
  const std::size_t n = std::min(single.size(), distributed.size());
  demo::TimingSamples single_sample(single.size()), single_trailer(single.size());
  demo::TimingSamples distributed_sample(distributed.size()), exchange(distributed.size()), trailer(distributed.size()),
      added(distributed.size());
  for (const LoopSample& a : single) {
    single_sample.add(us(a.sample_ns));
    single_trailer.add(us(a.trailer_solve_ns));
  }
  for (std::size_t j = 0; j < n && report.first_difference < 0; ++j) {
    if (single[j].tractor_rad == distributed[j].tractor_rad && single[j].trailer_rad == distributed[j].trailer_rad) {
      ++report.identical_samples;
    } else {
      report.first_difference = static_cast<std::int64_t>(j);
    }
  }
  for (const LoopSample& b : distributed) {
    distributed_sample.add(us(b.sample_ns));
    if (b.partner_on_time) {
      exchange.add(us(b.exchange_ns));
      trailer.add(us(b.trailer_solve_ns));
      added.add(us(b.exchange_ns - b.trailer_solve_ns));
    }
  }
  report.single_sample = single_sample.summary();
  report.single_trailer_solve = single_trailer.summary();
  report.distributed_sample = distributed_sample.summary();
  report.exchange = exchange.summary();
  report.trailer_solve = trailer.summary();
  report.added = added.summary();
  return report;
}

}  // namespace hitch::distributed
