#pragma once
// Small components that exercise the runtime in tests: a tick source, a gain stage, a seeded
// noisy filter, a worker that can overrun in three ways, a failing component, an event sink.
#include <array>
#include <atomic>
#include <cstdint>
#include <random>

#include "framework/runtime/component.hpp"
#include "framework/runtime/registry.hpp"

namespace hitch::rt::testing {

struct TickSample {
  std::uint64_t tick = 0;
  double value = 0;
};

struct Plan {
  std::array<double, 4> steering_rad{};  // generic horizon of values; the framework knows no plants
  std::uint64_t computed_at_tick = 0;
  std::uint32_t shifts = 0;
};

// Writes the release tick and tick * scale.
class TickSource final : public Component {
 public:
  OutputPort<TickSample> out{*this, "out"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  ReturnCode step(const StepContext& context) noexcept override;

 private:
  double scale_ = 1;
};

// out = gain * in, carrying the input's tick.
class Gain final : public Component {
 public:
  InputPort<TickSample> in{*this, "in"};
  OutputPort<TickSample> out{*this, "out"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  ReturnCode step(const StepContext& context) noexcept override;

 private:
  double gain_ = 1;
};

// A first-order filter of its input plus seeded noise: deterministic given the seed.
class NoisyFilter final : public Component {
 public:
  InputPort<TickSample> in{*this, "in"};
  OutputPort<TickSample> out{*this, "out"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  ReturnCode step(const StepContext& context) noexcept override;

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 0.1};
  double state_ = 0;
};

// A worker-style planner: plan[i] = input value + i. Misbehaves on demand (from the test thread):
// spin_ms busy-waits (a solver stuck in a loop, ignoring its deadline), cooperative_timeout
// returns timed_out, fail returns error. Its fallback shifts the previous plan by one sample.
class Planner final : public Component {
 public:
  InputPort<TickSample> in{*this, "in"};
  OutputPort<Plan> plan{*this, "plan"};
  std::atomic<int> spin_ms{0};               // next step only
  std::atomic<bool> cooperative_timeout{false};  // next step only
  std::atomic<bool> fail{false};             // next step only
  std::atomic<std::uint64_t> steps_run{0};

  static void shift_plan(Plan& p) noexcept;

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  ReturnCode step(const StepContext& context) noexcept override;
};

// Keeps the events it receives (up to 64) for the test to read.
class EventSink final : public Component {
 public:
  std::array<Event, 64> received{};
  std::array<std::uint64_t, 64> received_at_tick{};
  std::size_t received_count = 0;
  std::uint64_t lost = 0;

  std::size_t count(EventKind kind) const noexcept;
  const Event* first(EventKind kind) const noexcept;
  std::uint64_t last_step_tick = 0;

 protected:
  ReturnCode step(const StepContext& context) noexcept override;
};

// Reads a plan every step and keeps the largest number of fallback shifts it saw.
class PlanMonitor final : public Component {
 public:
  InputPort<Plan> plan{*this, "plan"};
  std::uint32_t max_shifts_seen = 0;
  std::uint64_t plans_seen = 0;

 protected:
  ReturnCode step(const StepContext& context) noexcept override;
};

// Refuses a configuration with `fail: true`; refuses activation with `fail_activate: true`.
class Picky final : public Component {
 public:
  OutputPort<TickSample> out{*this, "out"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  ReturnCode on_activate() override;
  ReturnCode step(const StepContext& context) noexcept override;

 private:
  bool fail_activate_ = false;
};

void register_test_components(ComponentRegistry& registry);

}  // namespace hitch::rt::testing

#include <memory>
#include <string>

#include "framework/runtime/runtime.hpp"

namespace hitch::rt::testing {

// Parses yaml_text as a deployment and builds it with the test components; fails the test
// (and returns nullptr) on any error.
std::unique_ptr<Runtime> make_runtime(const std::string& yaml_text, RuntimeOptions options = {});

template <typename C>
C& component_as(Runtime& runtime, const std::string& name) {
  return static_cast<C&>(runtime.component(*runtime.index_of(name)));
}

}  // namespace hitch::rt::testing
