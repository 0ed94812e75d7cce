#pragma once
// The faults' memory between ticks: when each was raised, what it requests, whether it is
// still held (active, within hold_s of clearing, or latched) and the events of its life.
// Latching faults clear only on an operator acknowledgement, and not while their cause is
// still there (panda: a latch cannot be reset by the same fault).
#include <array>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/supervisor_config.hpp"
#include "supervisor/supervisor_event.hpp"

namespace hitch::supervisor {

struct FaultRecord {
  bool active = false;
  bool held = false;
  bool latched = false;
  double onset_s = 0.0;
  double last_active_s = 0.0;
  Mode request = Mode::kIdle;  // kIdle: requests nothing (report only)
  FaultReport onset;           // the report that raised it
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
};

}  // namespace hitch::supervisor
