#include "framework/runtime/event.hpp"

namespace hitch::rt {

std::string_view to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::deadline_overrun: return "deadline_overrun";
    case EventKind::persistent_overrun: return "persistent_overrun";
    case EventKind::cycle_slip: return "cycle_slip";
    case EventKind::watchdog_expired: return "watchdog_expired";
    case EventKind::watchdog_recovered: return "watchdog_recovered";
    case EventKind::component_error: return "component_error";
    case EventKind::stale_input: return "stale_input";
    case EventKind::input_fresh: return "input_fresh";
    case EventKind::component_recovered: return "component_recovered";
    case EventKind::events_lost: return "events_lost";
  }
  return "unknown";
}

}  // namespace hitch::rt
