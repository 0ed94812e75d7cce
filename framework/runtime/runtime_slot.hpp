#pragma once
// The runtime's bookkeeping for one component (private to the runtime's sources).
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/runtime/component.hpp"
#include "framework/runtime/deployment.hpp"
#include "framework/runtime/health.hpp"
#include "framework/runtime/worker.hpp"

namespace hitch::rt {

enum class LifecycleRequest : std::uint8_t { none, activate, deactivate, recover };

struct InputBookkeeping {
  InputPortBase* port = nullptr;
  std::int64_t max_age_ns = 0;
  bool stale = false;
};

struct Slot {
  explicit Slot(std::uint32_t overrun_limit) : leaky(2, overrun_limit) {}

  std::uint16_t index = 0;
  std::unique_ptr<Component> component;
  ComponentSpec spec;
  std::uint32_t divisor = 1;
  std::uint32_t offset = 0;
  std::int64_t period_ns = 0;
  std::uint64_t deadline_ticks = 0;  // a worker's deadline, in base ticks after its release
  std::vector<InputBookkeeping> inputs;
  std::vector<std::uint32_t> output_record_ids;  // record port id per output (index 0: health)
  std::uint32_t first_input_record_id = 0;

  std::unique_ptr<Worker> worker;
  bool job_pending = false;         // released, not yet collected
  bool abandoned = false;           // real time: the job missed its deadline and still runs
  std::uint64_t deadline_tick = 0;
  std::int64_t release_ns = 0;
  std::int64_t simulated_exec_ns = 0;
  std::int64_t simulated_busy_until_ns = 0;  // lockstep: a simulated overrun keeps it busy
  std::uint64_t job_step = 0;
  std::uint64_t fallback_tick = ~0ULL;

  std::uint64_t releases = 0;
  LeakyCounter leaky;
  ComponentHealth health;
  bool watchdog_armed = false;
  std::uint64_t steps_at_last_check = 0;

  std::uint64_t event_cursor = 0;
  std::vector<Event> event_scratch;  // sized to the ring at build

  std::atomic<std::int64_t> extra_ns{0};
  std::atomic<std::uint32_t> extra_steps{0};
  std::atomic<LifecycleRequest> request{LifecycleRequest::none};
};

}  // namespace hitch::rt
