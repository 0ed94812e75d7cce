#pragma once
// The base of every component: a lifecycle as Orocos RTT's TaskCore (unconfigured ->
// configure -> inactive -> activate -> active -> deactivate -> inactive; an error state left by
// recover), ports declared as members, and step() run by the runtime at its rate group's rate.
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <new>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "framework/runtime/event.hpp"
#include "framework/runtime/health.hpp"
#include "framework/runtime/port.hpp"
#include "framework/runtime/return_code.hpp"

namespace hitch::rt {

class Clock;

struct StepContext {
  std::uint64_t tick = 0;           // base tick of the release
  std::int64_t now_ns = 0;          // clock time of the release; the step's outputs carry it
  std::int64_t period_ns = 0;       // of the component's rate group
  std::int64_t deadline_ns = 0;     // now_ns + budget: past it the result is not used
  const Clock* clock = nullptr;     // for a cooperative timeout: compare clock->now_ns() to deadline_ns
  std::span<const Event> events;    // events since the previous step (event subscribers only)
  std::uint64_t events_lost = 0;    // events the subscriber missed because the ring overflowed
};

class Component {
 public:
  Component();
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  // Components are built zeroed: the padding of the samples they keep as members is then the
  // same in every run, so a record compares bit for bit with its replay.
  // (The aligned forms too: an over-aligned component, one with Eigen members, must keep its
  // alignment.)
  static void* operator new(std::size_t bytes);
  static void* operator new(std::size_t bytes, std::align_val_t alignment);
  static void operator delete(void* p) noexcept;
  static void operator delete(void* p, std::align_val_t alignment) noexcept;

  // The lifecycle; the runtime calls these, tests and replay may too.
  ReturnCode configure(const YAML::Node& parameters, std::uint64_t seed);
  ReturnCode activate();
  ReturnCode deactivate();
  ReturnCode recover();
  ReturnCode run_step(const StepContext& context) noexcept;  // step() if active; error -> error state

  LifecycleState state() const noexcept { return state_; }
  // Why the last configure() was refused, in the component's words (empty if it gave none):
  // the runtime reports it at the component's line of the deployment file.
  const std::string& configuration_error() const noexcept { return configuration_error_; }
  const std::string& name() const noexcept { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }

  std::span<OutputPortBase* const> outputs() const noexcept { return outputs_; }
  std::span<InputPortBase* const> inputs() const noexcept { return inputs_; }
  OutputPortBase* find_output(const std::string& port_name) const noexcept;
  InputPortBase* find_input(const std::string& port_name) const noexcept;
  OutputPort<ComponentHealth>& health_port() noexcept { return health_; }

  // Called once by Runtime::build when every component of the deployment exists, with their
  // names by index (Event::component): an event subscriber learns which source is which.
  virtual void on_graph_names(const std::vector<std::string>& names) { (void)names; }

  void register_output(OutputPortBase& port) { outputs_.push_back(&port); }
  void register_input(InputPortBase& port) { inputs_.push_back(&port); }

 protected:
  // Allocate and size everything here: step must not allocate. parameters is the component's
  // "parameters" node of the deployment file (may be undefined); seed is the deployment's.
  virtual ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed);
  // on_configure's way to refuse with the reason: `return refuse_configuration(error);`.
  ReturnCode refuse_configuration(std::string reason) {
    configuration_error_ = std::move(reason);
    return ReturnCode::error;
  }
  virtual ReturnCode on_activate();
  virtual ReturnCode step(const StepContext& context) noexcept = 0;
  virtual ReturnCode on_deactivate();
  virtual ReturnCode on_recover();

 private:
  std::string name_;
  std::string configuration_error_;
  std::atomic<LifecycleState> state_{LifecycleState::unconfigured};  // a worker thread may set error
  std::vector<OutputPortBase*> outputs_;
  std::vector<InputPortBase*> inputs_;
  OutputPort<ComponentHealth> health_{*this, "health"};
};

}  // namespace hitch::rt
