#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::supervisor {

const char* to_string(SupervisorEventKind kind) noexcept {
  switch (kind) {
    case SupervisorEventKind::kModeChange: return "mode_change";
    case SupervisorEventKind::kFaultRaised: return "fault_raised";
    case SupervisorEventKind::kFaultCleared: return "fault_cleared";
    case SupervisorEventKind::kFaultReleased: return "fault_released";
    case SupervisorEventKind::kRequestRefused: return "request_refused";
    case SupervisorEventKind::kComponentRestart: return "component_restart";
  }
  return "unknown";
}

}  // namespace hitch::supervisor
