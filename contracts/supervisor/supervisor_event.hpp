#pragma once
// Events the supervisor emits: every mode transition and every fault's onset, clearing and
// acknowledgement, with the monitor, the value and the threshold. Strings are static (or owned
// by the supervisor's configuration), so an event is plain data that the caller drains from a
// fixed-capacity ring without any allocation per tick.
#include <array>
#include <cstddef>
#include <cstdint>

#include "contracts/supervisor/fault.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::supervisor {

enum class SupervisorEventKind : std::uint8_t {
  kModeChange = 0,  // from -> to, because of `reason` (a fault name or an operator request)
  kFaultRaised,     // a monitor's condition became true
  kFaultCleared,    // its cause went away (the hold time starts)
  kFaultReleased,   // held or latched fault released (hold time over, or acknowledged)
  kRequestRefused,  // an operator request that a held fault forbids (reason says which), or a
                    // restart beyond the restart budget (reason "restart_limit")
  kComponentRestart,  // a crashed component (subject) restarted; reason: what showed it crashed
};
const char* to_string(SupervisorEventKind kind) noexcept;

struct SupervisorEvent {
  SupervisorEventKind kind = SupervisorEventKind::kModeChange;
  double t_s = 0.0;
  Mode from = Mode::kIdle;
  Mode to = Mode::kIdle;
  bool has_fault = false;          // false for operator- and standstill-driven transitions
  Fault fault = Fault::kGpsDropout;
  const char* reason = "";         // fault name, or "engaged", "resumed", "operator_stop",
                                   // "path_complete", "standstill", "recovered"
  const char* monitor = "";        // "gps_monitor", ..., "operator"
  const char* subject = "";        // antenna, axle, solver, component or message name
  FaultAction action = FaultAction::kReport;
  double value = 0.0;              // what triggered it
  double threshold = 0.0;          // what it was compared with
};

// Single-producer ring, drained by the caller after step(). When full the newest events are
// dropped and counted (dropped()), never silently lost.
template <std::size_t Capacity>
class EventRing {
 public:
  bool push(const SupervisorEvent& event) noexcept {
    if (size_ == Capacity) { ++dropped_; return false; }
    events_[(head_ + size_) % Capacity] = event;
    ++size_;
    return true;
  }
  bool pop(SupervisorEvent& event) noexcept {
    if (size_ == 0) return false;
    event = events_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return true;
  }
  std::size_t size() const noexcept { return size_; }
  std::size_t dropped() const noexcept { return dropped_; }
  static constexpr std::size_t capacity() noexcept { return Capacity; }

 private:
  std::array<SupervisorEvent, Capacity> events_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
};

inline constexpr std::size_t kSupervisorEventCapacity = 256;
using SupervisorEventRing = EventRing<kSupervisorEventCapacity>;

}  // namespace hitch::supervisor
