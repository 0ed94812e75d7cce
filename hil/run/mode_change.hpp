#pragma once
// One supervisor mode transition as summary.json's `modes` lists it.
#include <string>

namespace hitch::hil {

struct ModeChange {
  double t_s = 0.0;
  std::string mode;
  std::string reason;
};

}  // namespace hitch::hil
