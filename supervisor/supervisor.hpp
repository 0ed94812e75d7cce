#pragma once
// The fault-tolerant supervisor. Each tick it reads plain inputs (GPS, estimator,
// solver statuses and timings, measurements and commands, component health, CAN), lets every
// monitor raise or clear faults, and arbitrates the mode in one place: the most severe request
// wins; a milder mode only after the cause has cleared for hold_s; SAFE_STOP and STOPPED are
// left only on an operator resume; latching faults clear only on acknowledgement.
// It never sees solver internals: statuses and timings only. After create(), step() does not
// allocate, lock, throw or log; events go into a fixed ring that the caller drains.
//
// Call step() at 20 Hz or faster (the HIL: at the low-level rate, 100 Hz) so that the
// detection budgets of hil-interface.md hold; docs/supervisor.md has the arithmetic.
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>

#include "contracts/supervisor/fault.hpp"
#include "contracts/controller_set.hpp"
#include "contracts/supervisor/mode.hpp"
#include "supervisor/stop_ramp.hpp"
#include "supervisor/supervisor_config.hpp"
#include "contracts/supervisor/supervisor_event.hpp"
#include "contracts/supervisor/supervisor_output.hpp"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::supervisor {

// Which controllers the mode runs: the shared contract's one mapping.
using contracts::ControllerSet;
using contracts::controller_set_of;
using contracts::to_string;

class Supervisor {
 public:
  static constexpr std::size_t kEventCapacity = kSupervisorEventCapacity;

  // Validates config (error: what is wrong, and nullptr returned). It is copied; all
  // allocation happens here.
  static std::unique_ptr<Supervisor> create(const SupervisorConfig& config, std::string& error);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // One tick at time t_s (seconds, non-decreasing; a NaN or earlier t_s is ignored and
  // counted in bad_time_count()). Never allocates, locks, throws or logs.
  // The output lives in the supervisor until its next step.
  const SupervisorOutput& step(const SupervisorInputs& inputs, double t_s) noexcept;

  // A component of the caller's (slot: 0 .. kMaxRestartSlots - 1, its name a literal or
  // configuration string) was found crashed: whether to restart it within SupervisorConfig::restart. The
  // restart is an event (component_restart, with the cause), a refusal too (request_refused,
  // "restart_limit"); a refused component stays down. Never allocates.
  bool request_restart(int slot, const char* component, const char* cause, double t_s) noexcept;

  // Events since the last drain, oldest first.
  bool pop_event(SupervisorEvent& event) noexcept;
  std::size_t pending_events() const noexcept;

  Mode mode() const noexcept;
  const SupervisorConfig& config() const noexcept;
  std::size_t bad_time_count() const noexcept;

 private:
  struct State;
  explicit Supervisor(std::unique_ptr<State> state) noexcept;
  std::unique_ptr<State> state_;
};

}  // namespace hitch::supervisor
