#include "framework/runtime/chain_deployment.hpp"

namespace hitch::rt {

std::string chain_deployment_yaml(std::size_t components, double base_rate_hz, bool monotonic,
                                  const RealtimeSettings& realtime) {
  std::string yaml = "base_rate_hz: " + std::to_string(base_rate_hz) + "\nclock: " +
                     (monotonic ? "monotonic" : "simulated") + "\nrealtime: {fifo_priority: " +
                     std::to_string(realtime.fifo_priority) + ", cpu: " + std::to_string(realtime.cpu) +
                     ", lock_memory: " + (realtime.lock_memory ? "true" : "false") + "}\n" +
                     "rate_groups: [{name: every_tick, divisor: 1}]\ncomponents:\n" +
                     "  - {name: c0, type: counter_source, rate_group: every_tick, budget_ms: 1}\n";
  std::string connections = "connections:\n";
  for (std::size_t i = 1; i < components; ++i) {
    yaml += "  - {name: c" + std::to_string(i) + ", type: counter_relay, rate_group: every_tick, budget_ms: 1}\n";
    connections += "  - {from: c" + std::to_string(i - 1) + ".out, to: c" + std::to_string(i) + ".in}\n";
  }
  return components > 1 ? yaml + connections : yaml;
}

}  // namespace hitch::rt
