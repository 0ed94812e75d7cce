#include "framework/runtime/runtime.hpp"

#include <algorithm>
#include <cstring>

#include "framework/runtime/runtime_slot.hpp"

namespace hitch::rt {

void LatenessStats::add(std::int64_t lateness_ns) noexcept {
  ++count_;
  max_ns_ = std::max(max_ns_, lateness_ns);
  if (samples_ns_.size() < samples_ns_.capacity()) samples_ns_.push_back(lateness_ns);
}

std::int64_t LatenessStats::percentile_ns(double p) const {
  if (samples_ns_.empty()) return 0;
  std::vector<std::int64_t> sorted = samples_ns_;
  std::sort(sorted.begin(), sorted.end());
  const double rank = p / 100.0 * static_cast<double>(sorted.size() - 1);
  return sorted[static_cast<std::size_t>(rank + 0.5)];
}

const Clock& Runtime::clock() const noexcept {
  if (lockstep()) return simulated_clock_;
  return monotonic_clock_;
}

bool Runtime::due(const Slot& slot) const noexcept {
  return tick_ >= slot.offset && (tick_ - slot.offset) % slot.divisor == 0;
}

void Runtime::run_lockstep(std::uint64_t ticks) noexcept {
  for (std::uint64_t i = 0; i < ticks; ++i) {
    tick();
    simulated_clock_.advance(deployment_.base_period_ns);
  }
}

void Runtime::tick() noexcept {
  if (!active_) return;
  now_ns_ = clock().now_ns();
  apply_requests();
  for (const std::size_t i : order_) {
    Slot& slot = *slots_[i];
    // Real time, publish on completion: a job that is done is collected at the next tick.
    const bool done_early = slot.spec.publish_on_completion && !lockstep() && slot.job_pending && slot.worker->done();
    if (slot.job_pending && (tick_ >= slot.deadline_tick || done_early)) collect(slot);
  }
  for (const std::size_t i : order_) {
    Slot& slot = *slots_[i];
    if (due(slot)) release(slot);
  }
  ++tick_;
  ++stats_.ticks;
}

void Runtime::apply_requests() noexcept {
  for (auto& owned : slots_) {
    Slot& slot = *owned;
    const LifecycleRequest request = slot.request.load(std::memory_order_acquire);
    if (request == LifecycleRequest::none) continue;
    if (slot.worker && (slot.worker->busy() || slot.job_pending)) continue;  // applied once the job is in
    slot.request.store(LifecycleRequest::none, std::memory_order_release);
    Component& component = *slot.component;
    ReturnCode result = ReturnCode::ok;
    if (request == LifecycleRequest::activate) {
      result = component.activate();
    } else if (request == LifecycleRequest::deactivate) {
      result = component.deactivate();
    } else if (request == LifecycleRequest::recover) {
      result = component.recover();
      if (result == ReturnCode::ok) {
        raise(slot, EventKind::component_recovered, 0);
        result = component.activate();
      }
    }
    if (result != ReturnCode::ok) raise(slot, EventKind::component_error, 0);
    slot.health.state = component.state();
  }
}

void Runtime::collect(Slot& slot) noexcept {
  slot.job_pending = false;
  Worker& worker = *slot.worker;
  const bool finished = worker.done();
  bool ready = finished;
  std::int64_t exec_ns = 0;
  if (lockstep()) {
    exec_ns = slot.simulated_exec_ns;
    ready = finished && exec_ns <= slot.spec.budget_ns;
    if (!ready) slot.simulated_busy_until_ns = slot.release_ns + exec_ns;
  } else {
    exec_ns = finished ? worker.exec_ns() : now_ns_ - slot.release_ns;
  }
  if (ready) {
    const ReturnCode result = worker.result();
    worker.acknowledge();
    finish(slot, result, exec_ns);
    return;
  }
  slot.health.last_exec_ns = exec_ns;
  slot.health.max_exec_ns = std::max(slot.health.max_exec_ns, exec_ns);
  overrun(slot, exec_ns, false);
  record_marker(slot, RecordKind::discarded, slot.job_step);
  fallback(slot);
  if (finished) {
    worker.acknowledge();  // lockstep: the job is in, but its simulated cost missed the deadline
    for (OutputPortBase* port : slot.component->outputs()) port->discard_staged();
  } else {
    slot.abandoned = true;  // its result is dropped when it finally returns
  }
}

void Runtime::release(Slot& slot) noexcept {
  // A worker's heartbeat is judged at its next release (its result is due by then); an inline
  // component's at the end of this release, so a crash or a disabled component is reported in
  // the tick it missed its step.
  const std::uint64_t steps_before = slot.health.steps;
  if (slot.spec.worker) watchdog(slot, slot.health.steps != slot.steps_at_last_check);
  run_release(slot);
  if (!slot.spec.worker) watchdog(slot, slot.health.steps != steps_before);
  slot.steps_at_last_check = slot.health.steps;
  publish_health(slot);
}

void Runtime::run_release(Slot& slot) noexcept {
  Component& component = *slot.component;
  slot.health.state = component.state();
  if (component.state() != LifecycleState::active) return;
  if (slot.worker) {
    Worker& worker = *slot.worker;
    // In lockstep a job past its simulated cost is busy until release + cost; a job that really
    // hung (past lockstep_wait_limit_s) is busy until it returns.
    const bool busy = worker.busy() || (lockstep() && now_ns_ < slot.simulated_busy_until_ns);
    if (busy) {
      ++slot.health.cycle_slips;
      raise(slot, EventKind::cycle_slip, now_ns_ - slot.release_ns);
      fallback(slot);
      return;
    }
    if (slot.abandoned) {
      // The abandoned job is back: its result is stale, but its true duration is telemetry.
      slot.health.max_exec_ns = std::max(slot.health.max_exec_ns, worker.exec_ns());
      worker.acknowledge();
      for (OutputPortBase* port : component.outputs()) port->discard_staged();
      slot.abandoned = false;
    }
  }
  latch_inputs(slot);
  ++slot.releases;
  record_step(slot);
  StepContext context;
  context.tick = tick_;
  context.now_ns = now_ns_;
  context.period_ns = slot.period_ns;
  context.deadline_ns = now_ns_ + slot.spec.budget_ns;
  context.clock = &clock();
  if (slot.spec.events) {
    gather_events(slot, context);
    record_events(slot, context.events);
  }

  std::int64_t extra_ns = 0;
  if (slot.extra_steps.load(std::memory_order_acquire) > 0) {
    extra_ns = slot.extra_ns.load(std::memory_order_acquire);
    slot.extra_steps.fetch_sub(1, std::memory_order_acq_rel);
  }
  slot.release_ns = now_ns_;
  if (slot.worker) {
    slot.job_pending = true;
    slot.job_step = slot.releases;
    slot.deadline_tick = tick_ + slot.deadline_ticks;
    slot.simulated_exec_ns = extra_ns;
    slot.worker->release(context, lockstep() ? 0 : extra_ns);
    // Lockstep waits for the job, so its result depends on the inputs only, never on timing.
    if (lockstep()) slot.worker->wait_done(deployment_.lockstep_wait_limit_s);
    // Lockstep, publish on completion: a job within its budget completes at its release time
    // plus its simulated execution time, so one without extra time is published in this tick,
    // before the components it feeds run.
    if (lockstep() && slot.spec.publish_on_completion && slot.worker->done() && extra_ns <= slot.spec.budget_ns) {
      const auto period = deployment_.base_period_ns;
      const auto completion_tick = tick_ + static_cast<std::uint64_t>((extra_ns + period - 1) / period);
      if (completion_tick == tick_) {
        collect(slot);
      } else {
        slot.deadline_tick = std::min(slot.deadline_tick, completion_tick);
      }
    }
  } else {
    const std::int64_t start_ns = lockstep() ? 0 : monotonic_clock_.now_ns();
    const ReturnCode result = component.run_step(context);
    if (!lockstep() && extra_ns > 0) monotonic_clock_.sleep_until(monotonic_clock_.now_ns() + extra_ns);
    const std::int64_t exec_ns = lockstep() ? extra_ns : monotonic_clock_.now_ns() - start_ns;
    slot.job_step = slot.releases;
    finish(slot, result, exec_ns);
  }
}

void Runtime::finish(Slot& slot, ReturnCode result, std::int64_t exec_ns) noexcept {
  slot.health.last_exec_ns = exec_ns;
  slot.health.max_exec_ns = std::max(slot.health.max_exec_ns, exec_ns);
  Component& component = *slot.component;
  if (result == ReturnCode::ok) {
    // An inline step cannot be pre-empted: past its budget its result is still the newest.
    if (exec_ns > slot.spec.budget_ns) {
      overrun(slot, exec_ns, false);
    } else {
      slot.leaky.on_time();
      slot.health.overrun_level = slot.leaky.level();
      slot.health.persistent_overrun = slot.leaky.tripped();
    }
    const auto outputs = component.outputs();
    for (std::size_t i = 1; i < outputs.size(); ++i) {
      if (!outputs[i]->written()) continue;
      record_output(slot, RecordKind::output, *outputs[i], slot.output_record_ids[i], slot.job_step);
      outputs[i]->commit(slot.release_ns);
    }
    ++slot.health.steps;
    return;
  }
  for (OutputPortBase* port : component.outputs()) port->discard_staged();
  record_marker(slot, RecordKind::discarded, slot.job_step);
  if (result == ReturnCode::timed_out) {
    overrun(slot, exec_ns, true);
    fallback(slot);
    ++slot.health.steps;  // it answered: late, but alive
    return;
  }
  ++slot.health.errors;
  slot.health.state = component.state();
  raise(slot, EventKind::component_error, exec_ns);
}

void Runtime::overrun(Slot& slot, std::int64_t exec_ns, bool cooperative) noexcept {
  ++slot.health.overruns;
  raise(slot, EventKind::deadline_overrun, exec_ns, cooperative);
  if (slot.leaky.overrun()) raise(slot, EventKind::persistent_overrun, exec_ns, cooperative);
  slot.health.overrun_level = slot.leaky.level();
  slot.health.persistent_overrun = slot.leaky.tripped();
}

void Runtime::fallback(Slot& slot) noexcept {
  if (slot.fallback_tick == tick_) return;
  slot.fallback_tick = tick_;
  const auto outputs = slot.component->outputs();
  for (std::size_t i = 1; i < outputs.size(); ++i) {
    if (outputs[i]->apply_fallback(now_ns_)) {
      record_output(slot, RecordKind::fallback, *outputs[i], slot.output_record_ids[i], slot.job_step);
    }
  }
}

void Runtime::watchdog(Slot& slot, bool beat) noexcept {
  // The heartbeat is the count of completed steps; a missed one expires the watchdog, which
  // stays expired (one event) until heartbeats resume.
  if (slot.watchdog_armed) {
    if (!beat && !slot.health.watchdog_expired) {
      slot.health.watchdog_expired = true;
      ++slot.health.watchdog_expiries;
      raise(slot, EventKind::watchdog_expired, now_ns_ - slot.release_ns);
    } else if (beat && slot.health.watchdog_expired) {
      slot.health.watchdog_expired = false;
      raise(slot, EventKind::watchdog_recovered, 0);
    }
  }
  slot.watchdog_armed = true;
}

void Runtime::latch_inputs(Slot& slot) noexcept {
  for (std::size_t i = 0; i < slot.inputs.size(); ++i) {
    InputBookkeeping& input = slot.inputs[i];
    input.port->latch(now_ns_, activation_ns_);
    if (input.max_age_ns <= 0) continue;
    const bool stale = input.port->age_ns() > input.max_age_ns;
    if (stale != input.stale) {
      input.stale = stale;
      raise(slot, stale ? EventKind::stale_input : EventKind::input_fresh, input.port->age_ns(), false,
            static_cast<std::uint16_t>(i));
    }
  }
}

void Runtime::gather_events(Slot& slot, StepContext& context) noexcept {
  const std::uint64_t capacity = event_ring_.size();
  std::uint64_t lost = 0;
  if (events_written_ - slot.event_cursor > capacity) {
    lost = events_written_ - slot.event_cursor - capacity;
    slot.event_cursor = events_written_ - capacity;
  }
  std::size_t count = 0;
  for (; slot.event_cursor < events_written_; ++slot.event_cursor) {
    slot.event_scratch[count++] = event_ring_[slot.event_cursor % capacity];
  }
  context.events = std::span<const Event>(slot.event_scratch.data(), count);
  context.events_lost = lost;
}

void Runtime::publish_health(Slot& slot) noexcept {
  slot.component->health_port().write(slot.health);
  slot.component->health_port().commit(now_ns_);
}

void Runtime::raise(Slot& slot, EventKind kind, std::int64_t measured_ns, bool cooperative,
                    std::uint16_t input) noexcept {
  Event event;
  event.kind = kind;
  event.cooperative = cooperative;
  event.component = slot.index;
  event.input = input;
  event.tick = tick_;
  event.time_ns = now_ns_;
  event.measured_ns = measured_ns;
  event_ring_[events_written_ % event_ring_.size()] = event;
  ++events_written_;
  ++stats_.events_raised;
  if (event_log_) event_log_->post(event);
}

void Runtime::record_step(const Slot& slot) noexcept {
  if (!recorder_) return;
  record_marker(slot, RecordKind::step, slot.releases);
  for (std::size_t i = 0; i < slot.inputs.size(); ++i) {
    const InputPortBase& port = *slot.inputs[i].port;
    RecordSlot record;
    record.kind = RecordKind::input;
    record.id = slot.first_input_record_id + static_cast<std::uint32_t>(i);
    record.tick = tick_;
    record.stamp_ns = port.stamp_ns();
    record.step = port.sequence();  // an input's sequence tells replay whether it was updated
    record.size = static_cast<std::uint32_t>(port.sample_bytes());
    std::memcpy(record.bytes.data(), port.latched_bytes(), port.sample_bytes());
    recorder_->push(record);
  }
}

void Runtime::record_events(const Slot& slot, std::span<const Event> events) noexcept {
  if (!recorder_) return;
  for (const Event& e : events) {
    RecordSlot record;
    record.kind = RecordKind::event;
    record.id = slot.index;
    record.tick = tick_;
    record.stamp_ns = e.time_ns;
    record.step = slot.releases;
    record.size = sizeof(Event);
    std::memcpy(record.bytes.data(), &e, sizeof(Event));
    recorder_->push(record);
  }
}

void Runtime::record_output(const Slot& slot, RecordKind kind, const OutputPortBase& port, std::uint32_t port_id,
                            std::uint64_t step) noexcept {
  if (!recorder_) return;
  RecordSlot record;
  record.kind = kind;
  record.id = port_id;
  record.tick = tick_;
  record.stamp_ns = kind == RecordKind::fallback ? now_ns_ : slot.release_ns;
  record.step = step;
  record.size = static_cast<std::uint32_t>(port.sample_bytes());
  if (kind == RecordKind::output) {
    std::memcpy(record.bytes.data(), port.staged_bytes(), port.sample_bytes());
  } else {
    std::int64_t stamp = 0;
    port.load_published(record.bytes.data(), stamp);
  }
  recorder_->push(record);
}

void Runtime::record_marker(const Slot& slot, RecordKind kind, std::uint64_t step) noexcept {
  if (!recorder_) return;
  RecordSlot record;
  record.kind = kind;
  record.id = slot.index;
  record.tick = tick_;
  record.stamp_ns = now_ns_;
  record.step = step;
  record.size = 0;
  if (kind == RecordKind::step) {
    const StepTiming timing{slot.period_ns, now_ns_ + slot.spec.budget_ns};
    record.size = sizeof(timing);
    std::memcpy(record.bytes.data(), &timing, sizeof(timing));
  }
  recorder_->push(record);
}

}  // namespace hitch::rt
