#include "app/distributed/trailer_process.hpp"

#include <algorithm>

#include "app/distributed/trailer_side.hpp"
#include "app/distributed/wall_clock.hpp"

namespace hitch::distributed {

TrailerProcessResult run_trailer_process(const TrailerProcessOptions& options, const std::atomic<bool>& stop) {
  TrailerProcessResult result;
  auto side = TrailerSide::create(options.nmpc, result.error);
  if (!side) return result;
  auto link = open_trailer_link(options.link, result.error);
  if (!link) return result;
  use_fine_timer_slack();
  if (options.fifo_priority > 0) {
    result.warnings = link->set_bridge_fifo_priority(std::max(1, options.fifo_priority - 10));
    if (std::string refused = use_fifo_priority(options.fifo_priority); !refused.empty()) result.warnings.push_back(refused);
  }
  const WallClock clock;
  const std::int64_t end_ns =
      options.run_s > 0.0 ? clock.now_ns() + static_cast<std::int64_t>(options.run_s * 1e9) : INT64_MAX;
  auto running = [&] { return !stop.load(std::memory_order_relaxed) && clock.now_ns() < end_ns; };
  // Answers sent before the tractor's reader is matched would be lost; requests wait in the queue.
  while (running() && !link->peer_matched()) clock.sleep_until(clock.now_ns() + 1'000'000);

  auto request = std::make_unique<hitch_msg_TrailerRequest>();
  auto newest = std::make_unique<hitch_msg_TrailerRequest>();
  hitch_msg_TrailerPlan reply{};
  while (running()) {
    bool have = false;
    while (link->try_take(*request)) {
      if (have) ++result.skipped;
      std::swap(request, newest);
      have = true;
    }
    if (!have) {
      clock.sleep_until(clock.now_ns() + options.poll_ns);
      continue;
    }
    if (side->answer(*newest, reply, &clock) != RequestRefusal::kAccepted) ++result.refused;
    if (!link->publish(reply)) ++result.queue_full;
  }
  result.answered = side->answered();
  return result;
}

}  // namespace hitch::distributed
