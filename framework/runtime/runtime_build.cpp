#include <algorithm>
#include <cmath>

#include "framework/runtime/execution_order.hpp"
#include "framework/runtime/runtime.hpp"
#include "framework/runtime/runtime_slot.hpp"

namespace hitch::rt {
namespace {

std::string list_ports(std::span<OutputPortBase* const> ports) {
  std::string names;
  for (const auto* port : ports) names += (names.empty() ? "" : ", ") + port->name();
  return names;
}
std::string list_ports(std::span<InputPortBase* const> ports) {
  std::string names;
  for (const auto* port : ports) names += (names.empty() ? "" : ", ") + port->name();
  return names.empty() ? "none" : names;
}

}  // namespace

Runtime::Runtime(Deployment deployment, RuntimeOptions options)
    : deployment_(std::move(deployment)), options_(std::move(options)), event_ring_(deployment_.event_capacity) {}

Runtime::~Runtime() {
  if (active_) deactivate();
  for (auto& slot : slots_) slot->worker.reset();
  event_log_.reset();
  recorder_.reset();
}

BuildResult Runtime::build(const Deployment& deployment, const ComponentRegistry& registry, RuntimeOptions options) {
  BuildResult result;
  auto error = [&](int line, const std::string& key, const std::string& message) {
    result.errors.push_back({deployment.file, line, key, message});
  };
  std::unique_ptr<Runtime> runtime(new Runtime(deployment, std::move(options)));
  for (std::size_t i = 0; i < deployment.components.size(); ++i) {
    const ComponentSpec& spec = deployment.components[i];
    const std::string key = "components[" + std::to_string(i) + "]";
    auto slot = std::make_unique<Slot>(spec.overrun_limit);
    slot->index = static_cast<std::uint16_t>(i);
    slot->spec = spec;
    slot->watchdog_armed = !spec.worker;  // a worker is first judged at its second release
    slot->component = registry.create(spec.type);
    if (!slot->component) {
      std::string known;
      for (const auto& name : registry.type_names()) known += (known.empty() ? "" : ", ") + name;
      error(spec.line, key + ".type", "unknown component type '" + spec.type + "' (registered: " + known + ")");
      continue;
    }
    slot->component->set_name(spec.name);
    if (slot->component->configure(spec.parameters, deployment.seed) != ReturnCode::ok) {
      const std::string& reason = slot->component->configuration_error();
      error(spec.line, key + ".parameters",
            "component '" + spec.name + "' refused its configuration" + (reason.empty() ? "" : ": " + reason));
    }
    const RateGroupSpec& group = *deployment.find_group(spec.rate_group);
    slot->divisor = group.divisor;
    slot->offset = group.offset;
    slot->period_ns = deployment.base_period_ns * group.divisor;
    slot->deadline_ticks = static_cast<std::uint64_t>(
        (spec.budget_ns + deployment.base_period_ns - 1) / deployment.base_period_ns);
    for (InputPortBase* port : slot->component->inputs()) slot->inputs.push_back({port, 0, false});
    if (spec.events) slot->event_scratch.resize(deployment.event_capacity);
    runtime->names_.push_back(spec.name);
    runtime->slots_.push_back(std::move(slot));
  }
  if (!result.errors.empty()) return result;

  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (std::size_t i = 0; i < deployment.connections.size(); ++i) {
    const ConnectionSpec& c = deployment.connections[i];
    const std::string key = "connections[" + std::to_string(i) + "]";
    const std::size_t from = *runtime->index_of(c.from_component);
    const std::size_t to = *runtime->index_of(c.to_component);
    Component& writer = *runtime->slots_[from]->component;
    Component& reader = *runtime->slots_[to]->component;
    OutputPortBase* output = writer.find_output(c.from_port);
    InputPortBase* input = reader.find_input(c.to_port);
    if (output == nullptr) {
      error(c.line, key + ".from", "component '" + c.from_component + "' has no output '" + c.from_port +
                                       "' (outputs: " + list_ports(writer.outputs()) + ")");
    }
    if (input == nullptr) {
      error(c.line, key + ".to", "component '" + c.to_component + "' has no input '" + c.to_port +
                                     "' (inputs: " + list_ports(reader.inputs()) + ")");
    }
    if (output == nullptr || input == nullptr) continue;
    if (output->type_key() != input->type_key()) {
      error(c.line, key, "type mismatch: " + c.from_component + "." + c.from_port + " is " + output->type_name() +
                             ", " + c.to_component + "." + c.to_port + " is " + input->type_name());
      continue;
    }
    input->connect(*output);
    for (auto& bookkeeping : runtime->slots_[to]->inputs) {
      if (bookkeeping.port == input) bookkeeping.max_age_ns = c.max_age_ns;
    }
    if (!c.delayed) edges.emplace_back(from, to);
  }
  if (!result.errors.empty()) return result;

  std::vector<bool> subscriber;
  for (const auto& slot : runtime->slots_) subscriber.push_back(slot->spec.events);
  OrderResult order = rt::execution_order(runtime->slots_.size(), edges, subscriber);
  if (!order.cycle.empty()) {
    std::string names;
    for (const std::size_t i : order.cycle) names += (names.empty() ? "" : ", ") + runtime->names_[i];
    // Named at the first undelayed connection between two of them.
    auto in_cycle = [&](const std::string& name) {
      for (const std::size_t i : order.cycle) {
        if (runtime->names_[i] == name) return true;
      }
      return false;
    };
    int line = 0;
    std::string key = "connections";
    for (std::size_t i = 0; i < deployment.connections.size(); ++i) {
      const ConnectionSpec& c = deployment.connections[i];
      if (c.delayed || !in_cycle(c.from_component) || !in_cycle(c.to_component)) continue;
      line = c.line;
      key = "connections[" + std::to_string(i) + "]";
      break;
    }
    error(line, key, "data-flow cycle among or downstream of: " + names +
                         "; mark one connection of the cycle 'delayed: true'");
    return result;
  }
  runtime->order_ = std::move(order.order);
  for (auto& slot : runtime->slots_) slot->component->on_graph_names(runtime->names_);

  if (!runtime->options_.record_path.empty()) {
    std::vector<RecordPortInfo> ports;
    for (auto& slot : runtime->slots_) {
      Component& component = *slot->component;
      const auto outputs = component.outputs();
      for (std::size_t p = 0; p < outputs.size(); ++p) {
        slot->output_record_ids.push_back(static_cast<std::uint32_t>(ports.size()));
        ports.push_back({slot->index, static_cast<std::uint16_t>(p), true, true,
                         static_cast<std::uint32_t>(outputs[p]->sample_bytes()),
                         component.name() + "." + outputs[p]->name(), outputs[p]->type_name()});
      }
      slot->first_input_record_id = static_cast<std::uint32_t>(ports.size());
      const auto inputs = component.inputs();
      for (std::size_t p = 0; p < inputs.size(); ++p) {
        ports.push_back({slot->index, static_cast<std::uint16_t>(p), false, inputs[p]->connected(),
                         static_cast<std::uint32_t>(inputs[p]->sample_bytes()),
                         component.name() + "." + inputs[p]->name(), inputs[p]->type_name()});
      }
    }
    for (const auto& port : ports) {
      if (port.sample_bytes > kMaxRecordBytes) {
        error(0, "record", "port " + port.name + " (" + std::to_string(port.sample_bytes) +
                               " bytes) is larger than a record slot (" + std::to_string(kMaxRecordBytes) + ")");
      }
    }
    if (!result.errors.empty()) return result;
    runtime->recorder_ = std::make_unique<RecordWriter>(runtime->options_.record_path, std::move(ports),
                                                        runtime->options_.record_capacity, runtime->lockstep(),
                                                        runtime->options_.record_metadata);
    if (!runtime->recorder_->ok()) {
      error(0, "record", "cannot write " + runtime->options_.record_path);
      return result;
    }
  } else {
    for (auto& slot : runtime->slots_) slot->output_record_ids.assign(slot->component->outputs().size(), 0);
  }
  result.runtime = std::move(runtime);
  return result;
}

bool Runtime::activate() {
  if (active_) return true;
  bool all = true;
  if (options_.event_sink && !event_log_) {
    event_log_ = std::make_unique<EventLog>(names_, options_.event_log_capacity, options_.event_sink);
  }
  for (const std::size_t i : order_) {
    Slot& slot = *slots_[i];
    if (slot.component->activate() != ReturnCode::ok) {
      warnings_.push_back("component '" + names_[i] + "' refused to activate");
      all = false;
    }
    slot.health.state = slot.component->state();
    if (slot.spec.worker && !slot.worker) {
      slot.worker = std::make_unique<Worker>(*slot.component, lockstep() ? nullptr : &monotonic_clock_);
    }
  }
  activation_ns_ = clock().now_ns();
  active_ = true;
  return all;
}

void Runtime::deactivate() {
  if (!active_) return;
  for (auto& slot : slots_) {
    if (slot->worker) {
      while (slot->worker->busy()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      slot->worker->acknowledge();
      slot->job_pending = false;
      slot->abandoned = false;
    }
  }
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    Slot& slot = *slots_[*it];
    if (slot.component->state() == LifecycleState::active) slot.component->deactivate();
    slot.health.state = slot.component->state();
  }
  active_ = false;
}

std::vector<std::string> Runtime::run_realtime(double seconds, LatenessStats* lateness) {
  std::vector<std::string> warnings;
  if (lockstep()) {
    warnings.push_back("run_realtime needs clock: monotonic; this deployment is lockstep");
    return warnings;
  }
  warnings = apply_realtime_settings(deployment_.realtime);
  const std::int64_t period = deployment_.base_period_ns;
  const auto ticks = static_cast<std::uint64_t>(std::llround(seconds * 1e9 / static_cast<double>(period)));
  const std::int64_t start_ns = monotonic_clock_.now_ns() + period;
  stop_requested_.store(false, std::memory_order_release);
  for (std::uint64_t n = 0; n < ticks && !stop_requested_.load(std::memory_order_acquire); ++n) {
    const std::int64_t wake_at = start_ns + static_cast<std::int64_t>(n) * period;
    monotonic_clock_.sleep_until(wake_at);
    const std::int64_t woke = monotonic_clock_.now_ns();
    if (lateness != nullptr) lateness->add(woke - wake_at);
    // A late tick runs at once (catching up), so every rate group keeps its count of releases.
    if (woke - wake_at > period) ++stats_.late_ticks;
    tick();
    stats_.max_tick_ns = std::max(stats_.max_tick_ns, monotonic_clock_.now_ns() - woke);
  }
  return warnings;
}

void Runtime::inject_extra_execution_time(std::size_t component, std::int64_t extra_ns, std::uint32_t steps) noexcept {
  if (component >= slots_.size()) return;
  slots_[component]->extra_ns.store(extra_ns, std::memory_order_release);
  slots_[component]->extra_steps.store(steps, std::memory_order_release);
}

void Runtime::request_activate(std::size_t component) noexcept {
  if (component < slots_.size()) slots_[component]->request.store(LifecycleRequest::activate, std::memory_order_release);
}
void Runtime::request_deactivate(std::size_t component) noexcept {
  if (component < slots_.size()) slots_[component]->request.store(LifecycleRequest::deactivate, std::memory_order_release);
}
void Runtime::request_recover(std::size_t component) noexcept {
  if (component < slots_.size()) slots_[component]->request.store(LifecycleRequest::recover, std::memory_order_release);
}

std::optional<std::size_t> Runtime::index_of(const std::string& name) const {
  const auto found = std::find(names_.begin(), names_.end(), name);
  if (found == names_.end()) return std::nullopt;
  return static_cast<std::size_t>(found - names_.begin());
}

Component& Runtime::component(std::size_t index) noexcept { return *slots_[index]->component; }
const ComponentHealth& Runtime::health(std::size_t index) const noexcept { return slots_[index]->health; }

RuntimeStats Runtime::stats() const noexcept {
  RuntimeStats stats = stats_;
  stats.event_log_dropped = event_log_ ? event_log_->dropped() : 0;
  stats.records_dropped = recorder_ ? recorder_->dropped() : 0;
  return stats;
}

void Runtime::flush_event_log() {
  if (event_log_) event_log_->flush();
}

}  // namespace hitch::rt
