#pragma once
// Trivial components for measuring the runtime itself (hitch_bench, hitch rt-jitter) and for
// smoke-testing deployment files: they move a counter along a chain and do nothing else.
#include <cstdint>

#include "framework/runtime/component.hpp"
#include "framework/runtime/registry.hpp"

namespace hitch::rt {

struct CounterSample {
  std::uint64_t count = 0;
  std::int64_t release_ns = 0;
};

// "counter_source": writes how many times it has stepped.
class CounterSource final : public Component {
 public:
  OutputPort<CounterSample> out{*this, "out"};

 protected:
  ReturnCode step(const StepContext& context) noexcept override;

 private:
  std::uint64_t count_ = 0;
};

// "counter_relay": passes its input on, adding one (so a chain's end shows the chain ran in order).
class CounterRelay final : public Component {
 public:
  InputPort<CounterSample> in{*this, "in"};
  OutputPort<CounterSample> out{*this, "out"};

 protected:
  ReturnCode step(const StepContext& context) noexcept override;
};

void register_builtin_components(ComponentRegistry& registry);

}  // namespace hitch::rt
