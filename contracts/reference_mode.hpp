#pragma once
// How the tracking reference places its targets (scenario key `reference`): the scenario
// chooses it, the vehicle's reference runs it, the HIL's report names it.
#include <cstdint>

namespace hitch::contracts {

enum class ReferenceMode : std::uint8_t { kPreview, kLookahead };

}  // namespace hitch::contracts
