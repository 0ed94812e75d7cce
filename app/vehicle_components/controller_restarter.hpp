#pragma once
// controller_restarter: applies the supervisor's restart requests (input `restart`, from
// supervisor.restart) through the runtime's lifecycle, the same way in every composition of the
// vehicle graph (the HIL's and hitch run's). A controller the supervisor found crashed and
// granted a restart (its restart budget, 3 in 60 s by default) is recovered if it failed or
// activated if it was stopped, at the next tick; its state is kept and it warm-starts when the
// mode next selects it. The restart and its cause are the supervisor's component_restart event.
// Runs on the cyclic thread after the supervisor; step never allocates.
#include <atomic>

#include "framework/runtime/registry.hpp"

namespace hitch::rt {
class Runtime;
}

namespace hitch::app {

// The runtime the restarter acts on: the composition sets it after Runtime::build and before
// the graph runs. Null (a replay, which has no lifecycle to act on) applies nothing.
struct RuntimeLifecycle {
  std::atomic<rt::Runtime*> runtime{nullptr};
};

void register_controller_restarter(rt::ComponentRegistry& registry, RuntimeLifecycle* lifecycle);

}  // namespace hitch::app
