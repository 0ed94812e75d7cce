#pragma once
// The order of components within a tick, derived from the declared data flow: a writer runs
// before its readers (Kahn's algorithm, ties broken by declaration order, so the order is
// the same on every run). Event subscribers run after all other components, so the events of
// a tick reach them in that tick; a component they feed through an undelayed connection runs
// after them (it sees their output of the tick), every other one sees it in the next tick.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace hitch::rt {

struct OrderResult {
  std::vector<std::size_t> order;   // component indices
  std::vector<std::size_t> cycle;   // non-empty: these components form an undelayed cycle
};

// edges: (writer, reader) pairs of undelayed connections; subscriber[i]: component i takes events.
OrderResult execution_order(std::size_t component_count, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                            const std::vector<bool>& subscriber);

}  // namespace hitch::rt
