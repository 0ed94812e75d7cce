// hitch_distributed_trailer_node DEPLOYMENT [RUN_S]: the trailer process of the two-process
// tests, run_trailer_process on the deployment's link until SIGTERM or RUN_S seconds.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "app/distributed/trailer_process.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DEPLOYMENT [RUN_S]\n", argv[0]);
    return 2;
  }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  hitch::distributed::TrailerProcessOptions options;
  std::string error;
  const auto link = hitch::distributed::load_link_settings(argv[1], error);
  if (!link) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  options.link = *link;
  options.run_s = argc > 2 ? std::atof(argv[2]) : 60.0;
  const auto result = hitch::distributed::run_trailer_process(options, g_stop);
  if (!result.error.empty()) {
    std::fprintf(stderr, "%s\n", result.error.c_str());
    return 2;
  }
  return 0;
}
