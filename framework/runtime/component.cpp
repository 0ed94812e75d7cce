#include "framework/runtime/component.hpp"

#include <cstring>

namespace hitch::rt {

void* Component::operator new(std::size_t bytes) {
  void* p = ::operator new(bytes);
  std::memset(p, 0, bytes);
  return p;
}

void* Component::operator new(std::size_t bytes, std::align_val_t alignment) {
  void* p = ::operator new(bytes, alignment);
  std::memset(p, 0, bytes);
  return p;
}

void Component::operator delete(void* p) noexcept { ::operator delete(p); }

void Component::operator delete(void* p, std::align_val_t alignment) noexcept { ::operator delete(p, alignment); }

Component::Component() = default;
Component::~Component() = default;

ReturnCode Component::on_configure(const YAML::Node&, std::uint64_t) { return ReturnCode::ok; }
ReturnCode Component::on_activate() { return ReturnCode::ok; }
ReturnCode Component::on_deactivate() { return ReturnCode::ok; }
ReturnCode Component::on_recover() { return ReturnCode::ok; }

ReturnCode Component::configure(const YAML::Node& parameters, std::uint64_t seed) {
  if (state_ != LifecycleState::unconfigured && state_ != LifecycleState::inactive) return ReturnCode::error;
  configuration_error_.clear();
  const ReturnCode result = on_configure(parameters, seed);
  state_ = result == ReturnCode::ok ? LifecycleState::inactive : LifecycleState::unconfigured;
  return result;
}

ReturnCode Component::activate() {
  if (state_ != LifecycleState::inactive) return ReturnCode::error;
  const ReturnCode result = on_activate();
  state_ = result == ReturnCode::ok ? LifecycleState::active : LifecycleState::error;
  return result;
}

ReturnCode Component::deactivate() {
  if (state_ != LifecycleState::active) return ReturnCode::error;
  const ReturnCode result = on_deactivate();
  state_ = result == ReturnCode::ok ? LifecycleState::inactive : LifecycleState::error;
  return result;
}

ReturnCode Component::recover() {
  if (state_ != LifecycleState::error) return ReturnCode::error;
  const ReturnCode result = on_recover();
  if (result == ReturnCode::ok) state_ = LifecycleState::inactive;
  return result;
}

ReturnCode Component::run_step(const StepContext& context) noexcept {
  if (state_ != LifecycleState::active) return ReturnCode::error;
  const ReturnCode result = step(context);
  if (result == ReturnCode::error) state_ = LifecycleState::error;
  return result;
}

OutputPortBase* Component::find_output(const std::string& port_name) const noexcept {
  for (OutputPortBase* port : outputs_) {
    if (port->name() == port_name) return port;
  }
  return nullptr;
}

InputPortBase* Component::find_input(const std::string& port_name) const noexcept {
  for (InputPortBase* port : inputs_) {
    if (port->name() == port_name) return port;
  }
  return nullptr;
}

}  // namespace hitch::rt
