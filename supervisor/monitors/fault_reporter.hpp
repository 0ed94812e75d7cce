#pragma once
// What the monitors report in one tick: for each fault whether its condition holds, the value
// and threshold that made it hold, and the action it asks for. Reset at every tick.
#include <array>

#include "supervisor/fault.hpp"
#include "supervisor/supervisor_config.hpp"

namespace hitch::supervisor {

struct FaultReport {
  bool active = false;
  const char* subject = "";  // antenna, axle, solver, component, message or signal name
  double value = 0.0;
  double threshold = 0.0;
  FaultAction action = FaultAction::kReport;
};

class FaultReporter {
 public:
  explicit FaultReporter(const std::array<FaultPolicy, kFaultCount>& policies) noexcept
      : policies_(policies) {}

  void begin_tick() noexcept { reports_.fill(FaultReport{}); }

  // The fault's configured action.
  void report(Fault fault, const char* subject, double value, double threshold) noexcept {
    report(fault, subject, value, threshold, policies_[static_cast<std::size_t>(index_of(fault))].action);
  }
  // An action of the source (a component's or a CAN message's): several sources of one fault
  // in one tick keep the first's subject and value and the most severe action.
  void report(Fault fault, const char* subject, double value, double threshold, FaultAction action) noexcept {
    FaultReport& r = reports_[static_cast<std::size_t>(index_of(fault))];
    if (!r.active) {
      r = FaultReport{true, subject, value, threshold, action};
    } else if (static_cast<int>(action) > static_cast<int>(r.action)) {
      r.action = action;
    }
  }

  const FaultReport& operator[](Fault fault) const noexcept {
    return reports_[static_cast<std::size_t>(index_of(fault))];
  }
  const FaultReport& at(int index) const noexcept { return reports_[static_cast<std::size_t>(index)]; }

 private:
  const std::array<FaultPolicy, kFaultCount>& policies_;
  std::array<FaultReport, kFaultCount> reports_{};
};

}  // namespace hitch::supervisor
