#include "framework/runtime/execution_order.hpp"

namespace hitch::rt {

OrderResult execution_order(std::size_t component_count, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                            const std::vector<bool>& subscriber) {
  OrderResult result;
  // Event subscribers run after the others, so they see every event of the tick; what they
  // feed through an undelayed connection runs after them, so it sees their output of the tick.
  std::vector<bool> late = subscriber;
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [from, to] : edges) {
      if (late[from] && !late[to]) late[to] = grew = true;
    }
  }
  for (const bool take_subscribers : {false, true}) {
    std::vector<std::size_t> pending;
    std::vector<std::size_t> indegree(component_count, 0);
    for (std::size_t i = 0; i < component_count; ++i) {
      if (late[i] == take_subscribers) pending.push_back(i);
    }
    auto in_pass = [&](std::size_t i) { return late[i] == take_subscribers; };
    for (const auto& [from, to] : edges) {
      if (in_pass(from) && in_pass(to) && from != to) ++indegree[to];
    }
    std::vector<bool> placed(component_count, false);
    for (std::size_t placed_count = 0; placed_count < pending.size(); ++placed_count) {
      std::size_t next = component_count;
      for (const std::size_t i : pending) {
        if (!placed[i] && indegree[i] == 0) {
          next = i;
          break;
        }
      }
      if (next == component_count) {
        for (const std::size_t i : pending) {
          if (!placed[i]) result.cycle.push_back(i);
        }
        return result;
      }
      placed[next] = true;
      result.order.push_back(next);
      for (const auto& [from, to] : edges) {
        if (from == next && in_pass(to) && to != next) --indegree[to];
      }
    }
  }
  return result;
}

}  // namespace hitch::rt
