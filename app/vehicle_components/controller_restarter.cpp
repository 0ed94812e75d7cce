#include "app/vehicle_components/controller_restarter.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "components/vehicle_ports/vehicle_ports.hpp"
#include "framework/runtime/runtime.hpp"

namespace hitch::app {
namespace {

namespace vp = vehicle_ports;

class ControllerRestarter final : public rt::Component {
 public:
  explicit ControllerRestarter(RuntimeLifecycle* lifecycle) : lifecycle_(lifecycle) { indices_.fill(kAbsent); }

  rt::InputPort<vp::RestartSample> restart{*this, "restart"};

  void on_graph_names(const std::vector<std::string>& names) override {
    for (std::size_t s = 0; s < indices_.size(); ++s) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == vp::kControllerComponentNames[s]) indices_[s] = i;
      }
    }
  }

  rt::ReturnCode step(const rt::StepContext&) noexcept override {
    rt::Runtime* runtime = lifecycle_ != nullptr ? lifecycle_->runtime.load(std::memory_order_acquire) : nullptr;
    const vp::RestartSample& requested = restart.value();
    for (std::size_t s = 0; s < indices_.size(); ++s) {
      if (requested.requests[s] == applied_.requests[s]) continue;
      applied_.requests[s] = requested.requests[s];
      if (runtime == nullptr || indices_[s] == kAbsent) continue;
      const rt::LifecycleState state = runtime->health(indices_[s]).state;
      if (state == rt::LifecycleState::error) {
        runtime->request_recover(indices_[s]);
      } else if (state == rt::LifecycleState::inactive) {
        runtime->request_activate(indices_[s]);
      }
    }
    return rt::ReturnCode::ok;
  }

 private:
  static constexpr std::size_t kAbsent = std::numeric_limits<std::size_t>::max();
  RuntimeLifecycle* lifecycle_;
  std::array<std::size_t, vp::kControllerComponents> indices_{};
  vp::RestartSample applied_{};  // the requests acted on so far
};

}  // namespace

void register_controller_restarter(rt::ComponentRegistry& registry, RuntimeLifecycle* lifecycle) {
  registry.add("controller_restarter", [lifecycle] { return std::make_unique<ControllerRestarter>(lifecycle); });
}

}  // namespace hitch::app
