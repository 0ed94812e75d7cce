#pragma once
// The supervisor's modes are the shared contract's (contracts/mode.hpp).
#include "contracts/mode.hpp"

namespace hitch::supervisor {

using contracts::is_tracking;
using contracts::kModeCount;
using contracts::Mode;
using contracts::more_severe;
using contracts::most_severe;
using contracts::to_string;

}  // namespace hitch::supervisor
