#pragma once
// The runtime: runs a deployment's components at their rate groups' rates, in data-flow order,
// each with a budget. Lockstep (simulated clock): the caller advances time and calls tick();
// every run of the same graph and seed gives the same trace. Real time (monotonic clock):
// run_realtime() sleeps to absolute tick times and never waits for a worker component.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/config/schema_validator.hpp"
#include "framework/runtime/clock.hpp"
#include "framework/runtime/component.hpp"
#include "framework/runtime/deployment.hpp"
#include "framework/runtime/event_log.hpp"
#include "framework/runtime/record_log.hpp"
#include "framework/runtime/registry.hpp"

namespace hitch::rt {

struct RuntimeStats {
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;          // real time: a tick that woke more than one base period late
  std::int64_t max_tick_ns = 0;          // real time: longest tick on the cyclic thread
  std::uint64_t events_raised = 0;
  std::uint64_t event_log_dropped = 0;   // the event log's queue was full
  std::uint64_t records_dropped = 0;     // the record queue was full (real time only)
};

// Wake-up lateness of the cyclic thread, in a buffer sized before the run.
class LatenessStats {
 public:
  explicit LatenessStats(std::size_t capacity) { samples_ns_.reserve(capacity); }
  void add(std::int64_t lateness_ns) noexcept;
  std::size_t count() const noexcept { return count_; }
  std::int64_t max_ns() const noexcept { return max_ns_; }
  std::int64_t percentile_ns(double p) const;  // 0 <= p <= 100, over the stored samples

 private:
  std::vector<std::int64_t> samples_ns_;
  std::size_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

struct RuntimeOptions {
  EventLog::Sink event_sink;          // where the logging thread writes event lines; none: not logged
  std::size_t event_log_capacity = 4096;
  std::string record_path;            // non-empty: record every port write at the boundaries
  std::size_t record_capacity = 4096;
  std::string record_metadata;        // written into the record's header (what rebuilds the graph)
};

class Runtime;
struct BuildResult {
  std::unique_ptr<Runtime> runtime;
  std::vector<config::ValidationError> errors;
};

struct Slot;

class Runtime {
 public:
  static BuildResult build(const Deployment& deployment, const ComponentRegistry& registry,
                           RuntimeOptions options = {});
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // Activates every component (in execution order) and starts the worker, logging and record
  // threads. Returns false and names the failures in warnings() if a component refused.
  bool activate();
  void deactivate();  // waits for running worker jobs, deactivates every component

  // Lockstep: one base tick at the clock's current time.
  void tick() noexcept;
  // Lockstep convenience: ticks times, advancing the simulated clock one base period after each.
  void run_lockstep(std::uint64_t ticks) noexcept;
  SimulatedClock& simulated_clock() noexcept { return simulated_clock_; }
  const Clock& clock() const noexcept;
  bool lockstep() const noexcept { return deployment_.clock == ClockKind::simulated; }

  // Real time: applies the deployment's real-time settings to the calling thread, then ticks at
  // absolute deadlines for `seconds` (or until request_stop). Returns the settings' warnings.
  std::vector<std::string> run_realtime(double seconds, LatenessStats* lateness = nullptr);
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_release); }

  // Fault hook: the next `steps` releases of a component take extra_ns longer. In lockstep this
  // is simulated time added to the step's cost, so the deadline logic is exact and repeatable;
  // in real time the step's thread sleeps that long after the step.
  void inject_extra_execution_time(std::size_t component, std::int64_t extra_ns, std::uint32_t steps) noexcept;

  // Lifecycle requests from any thread, applied at the start of the next tick.
  void request_activate(std::size_t component) noexcept;
  void request_deactivate(std::size_t component) noexcept;
  void request_recover(std::size_t component) noexcept;  // recover, then activate

  std::optional<std::size_t> index_of(const std::string& name) const;
  Component& component(std::size_t index) noexcept;
  const ComponentHealth& health(std::size_t index) const noexcept;
  const std::vector<std::string>& component_names() const noexcept { return names_; }
  const std::vector<std::size_t>& execution_order() const noexcept { return order_; }
  RuntimeStats stats() const noexcept;
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }
  std::uint64_t tick_count() const noexcept { return tick_; }
  std::int64_t base_period_ns() const noexcept { return deployment_.base_period_ns; }
  void flush_event_log();  // blocks until the logging thread has written every posted event

 private:
  Runtime(Deployment deployment, RuntimeOptions options);
  bool due(const Slot& slot) const noexcept;
  void apply_requests() noexcept;
  void collect(Slot& slot) noexcept;
  void release(Slot& slot) noexcept;
  void run_release(Slot& slot) noexcept;
  void finish(Slot& slot, ReturnCode result, std::int64_t exec_ns) noexcept;
  void overrun(Slot& slot, std::int64_t exec_ns, bool cooperative) noexcept;
  void fallback(Slot& slot) noexcept;
  void watchdog(Slot& slot, bool beat) noexcept;
  void latch_inputs(Slot& slot) noexcept;
  void gather_events(Slot& slot, StepContext& context) noexcept;
  void publish_health(Slot& slot) noexcept;
  void raise(Slot& slot, EventKind kind, std::int64_t measured_ns, bool cooperative = false,
             std::uint16_t input = kNoPort) noexcept;
  void record_step(const Slot& slot) noexcept;
  void record_output(const Slot& slot, RecordKind kind, const OutputPortBase& port, std::uint32_t port_id,
                     std::uint64_t step) noexcept;
  void record_marker(const Slot& slot, RecordKind kind, std::uint64_t step) noexcept;
  void record_events(const Slot& slot, std::span<const Event> events) noexcept;

  Deployment deployment_;
  RuntimeOptions options_;
  SimulatedClock simulated_clock_;
  MonotonicClock monotonic_clock_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<std::string> names_;
  std::vector<std::size_t> order_;
  std::vector<Event> event_ring_;
  std::uint64_t events_written_ = 0;
  std::unique_ptr<EventLog> event_log_;
  std::unique_ptr<RecordWriter> recorder_;
  std::vector<std::string> warnings_;
  std::uint64_t tick_ = 0;
  std::int64_t now_ns_ = 0;
  std::int64_t activation_ns_ = 0;
  bool active_ = false;
  RuntimeStats stats_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace hitch::rt
