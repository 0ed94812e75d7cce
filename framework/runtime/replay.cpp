#include "framework/runtime/replay.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <vector>

namespace hitch::rt {
namespace {

struct RecordedStep {
  std::uint64_t tick = 0;
  std::int64_t now_ns = 0;
  StepTiming timing{};
  std::vector<const Record*> inputs;
  std::vector<const Record*> outputs;
  std::vector<Event> events;
  bool discarded = false;
};

}  // namespace

ReplayResult replay_component(const RecordedLog& log, const std::string& name, Component& component) {
  ReplayResult result;
  const std::string prefix = name + ".";
  std::optional<std::uint16_t> index;
  std::map<std::uint32_t, std::size_t> input_of, output_of;  // port table id -> port index
  for (std::uint32_t id = 0; id < log.ports.size(); ++id) {
    const RecordPortInfo& port = log.ports[id];
    if (port.name.rfind(prefix, 0) != 0) continue;
    index = port.component;
    const std::string port_name = port.name.substr(prefix.size());
    if (port.is_output) {
      const OutputPortBase* mine = component.find_output(port_name);
      if (mine == nullptr || mine->sample_bytes() != port.sample_bytes || port.port >= component.outputs().size()) {
        result.error = "the log's output " + port.name + " does not match the component";
        return result;
      }
      output_of[id] = port.port;
    } else {
      const InputPortBase* mine = component.find_input(port_name);
      if (mine == nullptr || mine->sample_bytes() != port.sample_bytes || port.port >= component.inputs().size()) {
        result.error = "the log's input " + port.name + " does not match the component";
        return result;
      }
      input_of[id] = port.port;
      if (port.connected) component.inputs()[port.port]->connect_for_replay();
    }
  }
  if (!index) {
    result.error = "the log has no component named " + name;
    return result;
  }

  std::map<std::uint64_t, RecordedStep> steps;
  std::uint64_t current = 0;
  std::int64_t record_end_ns = 0;  // the last tick the record reached, of any component
  for (const Record& record : log.records) {
    if (record.kind == RecordKind::step) record_end_ns = std::max(record_end_ns, record.stamp_ns);
    const bool by_component =
        record.kind == RecordKind::step || record.kind == RecordKind::discarded || record.kind == RecordKind::event;
    if (by_component && record.id != *index) continue;
    if (record.kind == RecordKind::step) {
      current = record.step;
      RecordedStep& step = steps[current];
      step.tick = record.tick;
      step.now_ns = record.stamp_ns;
      if (record.bytes.size() == sizeof(StepTiming)) std::memcpy(&step.timing, record.bytes.data(), sizeof(StepTiming));
    } else if (record.kind == RecordKind::input && input_of.count(record.id) && steps.count(current)) {
      steps[current].inputs.push_back(&record);
    } else if (record.kind == RecordKind::output && output_of.count(record.id)) {
      steps[record.step].outputs.push_back(&record);
    } else if (record.kind == RecordKind::discarded) {
      steps[record.step].discarded = true;
    } else if (record.kind == RecordKind::event && record.bytes.size() == sizeof(Event)) {
      Event e;
      std::memcpy(&e, record.bytes.data(), sizeof(Event));
      steps[record.step].events.push_back(e);
    }
  }

  for (auto& [number, step] : steps) {
    for (const Record* input : step.inputs) {
      InputPortBase& port = *component.inputs()[input_of[input->id]];
      if (input->step > 0) port.inject(input->bytes.data(), input->stamp_ns, input->step, step.now_ns);
    }
    StepContext context;
    context.tick = step.tick;
    context.now_ns = step.now_ns;
    context.period_ns = step.timing.period_ns;
    context.deadline_ns = step.timing.deadline_ns;
    context.events = std::span<const Event>(step.events.data(), step.events.size());
    component.run_step(context);
    ++result.steps;
    const auto outputs = component.outputs();
    // A worker publishes at its deadline or later; a record that ends before a release's
    // deadline (the run was stopped while it solved) holds neither its outputs nor a discard.
    const bool never_resolved = !step.discarded && step.outputs.empty() && record_end_ns < step.timing.deadline_ns;
    if (never_resolved) ++result.unresolved_steps;
    if (!step.discarded && !never_resolved) {
      std::vector<bool> recorded(outputs.size(), false);
      for (const Record* output : step.outputs) {
        const std::size_t p = output_of[output->id];
        recorded[p] = true;
        ++result.compared_outputs;
        const bool same = outputs[p]->written() && outputs[p]->staged_matches(output->bytes.data());
        if (!same && result.mismatches++ == 0) {
          result.first_mismatch = "tick " + std::to_string(step.tick) + " (step " + std::to_string(number) + "): " +
                                  name + "." + outputs[p]->name() + " differs from the record";
          result.first_mismatch_tick = step.tick;
        }
      }
      for (std::size_t p = 1; p < outputs.size(); ++p) {
        if (outputs[p]->written() && !recorded[p] && result.mismatches++ == 0) {
          result.first_mismatch = "tick " + std::to_string(step.tick) + " (step " + std::to_string(number) + "): " +
                                  name + "." + outputs[p]->name() + " was written but the record has no such output";
          result.first_mismatch_tick = step.tick;
        }
      }
    }
    for (OutputPortBase* port : outputs) port->commit(step.now_ns);
  }
  return result;
}

}  // namespace hitch::rt
