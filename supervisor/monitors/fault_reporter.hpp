#pragma once
// What the monitors report in one tick: for each fault whether its condition holds, the value
// and threshold that made it hold, and the action it asks for. Reset at every tick.
#include <array>
#include <cstring>

#include "contracts/supervisor/fault.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::supervisor {

inline constexpr int kMaxFaultSubjects = 4;

struct FaultReport {
  bool active = false;
  const char* subject = "";  // antenna, axle, solver, component, message or signal name
  double value = 0.0;
  double threshold = 0.0;
  FaultAction action = FaultAction::kReport;  // response.action
  FaultResponse response;                     // the policy for its subjects (stricter of them)
  // Every subject that reported it this tick (the first kMaxFaultSubjects), the first included:
  // a second source of a fault already active is an event of its own.
  std::array<const char*, kMaxFaultSubjects> subjects{};
  int subject_count = 0;
};

class FaultReporter {
 public:
  explicit FaultReporter(const std::array<FaultPolicy, kFaultCount>& policies) noexcept
      : policies_(policies) {}

  void begin_tick() noexcept { reports_.fill(FaultReport{}); }

  // The fault's configured response for the subject.
  void report(Fault fault, const char* subject, double value, double threshold) noexcept {
    add(fault, subject, value, threshold, policy(fault).for_subject(subject));
  }
  // An action of the source (a component's or a CAN message's) in place of the policy's:
  // several sources of one fault in one tick keep the first's subject and value and the
  // stricter response.
  // A response the policy gives that subject itself is more specific and stands.
  void report(Fault fault, const char* subject, double value, double threshold, FaultAction action) noexcept {
    const FaultPolicy& p = policy(fault);
    if (&p.for_subject(subject) != &p) {
      add(fault, subject, value, threshold, p.for_subject(subject));
      return;
    }
    FaultResponse response = p;
    response.action = action;
    if (static_cast<int>(response.then) < static_cast<int>(action)) response.then = action;
    add(fault, subject, value, threshold, response);
  }

  const FaultReport& operator[](Fault fault) const noexcept {
    return reports_[static_cast<std::size_t>(index_of(fault))];
  }
  const FaultReport& at(int index) const noexcept { return reports_[static_cast<std::size_t>(index)]; }

  // Subject names are string literals or configuration strings: equal names, equal subject.
  static bool same_subject(const char* a, const char* b) noexcept { return std::strcmp(a, b) == 0; }

 private:
  const FaultPolicy& policy(Fault fault) const noexcept { return policies_[static_cast<std::size_t>(index_of(fault))]; }
  void add(Fault fault, const char* subject, double value, double threshold, const FaultResponse& response) noexcept {
    FaultReport& r = reports_[static_cast<std::size_t>(index_of(fault))];
    if (!r.active) {
      r = FaultReport{};
      r.active = true;
      r.subject = subject;
      r.value = value;
      r.threshold = threshold;
      r.response = response;
    } else {
      r.response = stricter(r.response, response);
    }
    r.action = r.response.action;
    add_subject(r, subject);
  }
  static void add_subject(FaultReport& r, const char* subject) noexcept {
    for (int i = 0; i < r.subject_count; ++i) {
      if (same_subject(r.subjects[static_cast<std::size_t>(i)], subject)) return;
    }
    if (r.subject_count < kMaxFaultSubjects) r.subjects[static_cast<std::size_t>(r.subject_count++)] = subject;
  }

  const std::array<FaultPolicy, kFaultCount>& policies_;
  std::array<FaultReport, kFaultCount> reports_{};
};

}  // namespace hitch::supervisor
