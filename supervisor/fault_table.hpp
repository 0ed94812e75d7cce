#pragma once
// The faults' memory between ticks: when each was raised, what it requests, whether it is
// still held (active, within its hold_s of clearing, or latched) and the events of its life.
// A fault requests its policy's action, and its `then` once it has been active longer than its
// ride_through_s. A latching fault latches when it requests a stop and then clears only on an
// operator acknowledgement, not while its cause is still there (panda: a latch cannot be reset
// by the same fault).
#include <array>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/supervisor_config.hpp"
#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::supervisor {

struct FaultRecord {
  bool active = false;
  bool held = false;
  bool latched = false;
  double onset_s = 0.0;
  double last_active_s = 0.0;
  Mode request = Mode::kIdle;  // kIdle: requests nothing (report only)
  FaultReport onset;           // the report that raised it
  FaultResponse response;      // the policy in force: the onset's, made stricter by later subjects
  // Time active since it was last released (its onsets while held add up: a fault whose
  // monitor restarts with the mode, as the solver windows do, keeps its ride-through time).
  double active_s = 0.0;
  bool rode_through = false;   // active_s beyond its ride_through_s: it requests `then`
  // The subjects raised since this onset (each has had its kFaultRaised event).
  std::array<const char*, kMaxFaultSubjects> raised_subjects{};
  int raised_count = 0;
};

// What an action requests in the current mode.
Mode requested_mode(FaultAction action, Mode current) noexcept;

class FaultTable {
 public:
  explicit FaultTable(const SupervisorConfig& config) noexcept : config_(config) {}

  void update(const FaultReporter& reports, double t_s, Mode mode, bool acknowledge,
              SupervisorEventRing& events) noexcept;

  // The most severe request of the held faults (kIdle when none), and the fault behind it
  // (the newest onset among equals); -1 when none.
  Mode request() const noexcept { return request_; }
  int cause() const noexcept { return cause_; }
  // The lowest speed cap of the held faults (kNoLimit when none caps it).
  double speed_limit_mps() const noexcept { return speed_limit_mps_; }
  const FaultRecord& record(int index) const noexcept { return records_[static_cast<std::size_t>(index)]; }
  const FaultRecord& record(Fault fault) const noexcept { return record(index_of(fault)); }

  FaultSet active() const noexcept;
  FaultSet held() const noexcept;
  FaultSet latched() const noexcept;

 private:
  void emit(SupervisorEventKind kind, int index, double t_s, Mode mode, const char* reason,
            SupervisorEventRing& events, const char* subject = nullptr) const noexcept;
  // A kFaultRaised event for every subject of the report not raised since the onset.
  void raise_new_subjects(FaultRecord& r, const FaultReport& report, int index, double t_s, Mode mode,
                          SupervisorEventRing& events) const noexcept;

  const SupervisorConfig& config_;
  std::array<FaultRecord, kFaultCount> records_{};
  Mode request_ = Mode::kIdle;
  int cause_ = -1;
  double speed_limit_mps_ = kNoLimit;
  bool started_ = false;
  double last_t_s_ = 0.0;
};

}  // namespace hitch::supervisor
