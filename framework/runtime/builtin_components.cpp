#include "framework/runtime/builtin_components.hpp"

namespace hitch::rt {

ReturnCode CounterSource::step(const StepContext& context) noexcept {
  out.write({++count_, context.now_ns});
  return ReturnCode::ok;
}

ReturnCode CounterRelay::step(const StepContext& context) noexcept {
  out.write({in.value().count + 1, context.now_ns});
  return ReturnCode::ok;
}

void register_builtin_components(ComponentRegistry& registry) {
  registry.add<CounterSource>("counter_source");
  registry.add<CounterRelay>("counter_relay");
}

}  // namespace hitch::rt
