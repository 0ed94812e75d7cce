#pragma once
// A deployment text for a chain of trivial components on one rate group: a counter source and
// relays after it. Used to measure the runtime's own cost and jitter.
#include <cstddef>
#include <string>

#include "framework/runtime/realtime.hpp"

namespace hitch::rt {

std::string chain_deployment_yaml(std::size_t components, double base_rate_hz, bool monotonic,
                                  const RealtimeSettings& realtime = {});

}  // namespace hitch::rt
