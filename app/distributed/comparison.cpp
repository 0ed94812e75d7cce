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
    PaperLoop loop(path, options.loop);
    run_samples(loop, controller, options.samples, options.period_ns, single);
  }

  const WallClock clock;
  const std::int64_t give_up_ns = clock.now_ns() + options.match_timeout_ns;
  while (!link.peer_matched()) {
    if (clock.now_ns() > give_up_ns) {
      report.error = "no trailer process matched within " + std::to_string(options.match_timeout_ns / 1'000'000'000) + " s";
      return report;
    }
    clock.sleep_until(clock.now_ns() + 5'000'000);
  }
  use_fine_timer_slack();
  std::vector<LoopSample> distributed;
  DistributedTractor controller(*side, link, options.exchange);
  {
    PaperLoop loop(path, options.loop);
    run_samples(loop, controller, options.samples, options.period_ns, distributed);
  }
  report.counts = controller.counts();
  report.single_samples = static_cast<std::uint32_t>(single.size());
  report.distributed_samples = static_cast<std::uint32_t>(distributed.size());

  const std::size_t n = std::min(single.size(), distributed.size());
  demo::TimingSamples single_sample(n), single_trailer(n), distributed_sample(n), exchange(n), trailer(n), added(n);
  for (std::size_t j = 0; j < n; ++j) {
    const LoopSample& a = single[j];
    const LoopSample& b = distributed[j];
    if (report.first_difference < 0) {
      if (a.tractor_rad == b.tractor_rad && a.trailer_rad == b.trailer_rad) {
        ++report.identical_samples;
      } else {
        report.first_difference = static_cast<std::int64_t>(j);
      }
    }
    single_sample.add(us(a.sample_ns));
    single_trailer.add(us(a.trailer_solve_ns));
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
