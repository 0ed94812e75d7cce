#pragma once
// Mode arbitration, in one place. The target is the most severe of: the nominal mode, the
// held faults' requests and the operator's (or the path's) stop. Escalation is immediate; a
// milder mode comes only when the faults that asked for the severer one have been released
// (the fault table's hold time), and SAFE_STOP or STOPPED are left only on an operator resume
// (unless resume_required is false). SAFE_STOP becomes STOPPED at standstill.
#include "supervisor/fault_table.hpp"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::supervisor {

class ModeArbiter {
 public:
  explicit ModeArbiter(const SupervisorConfig& config) noexcept
      : nominal_(config.nominal_mode), resume_required_(config.resume_required) {}

  // Returns true when the mode changed this call.
  bool step(double t_s, const OperatorInput& op, const FaultTable& faults, SupervisorEventRing& events) noexcept;
  // The safe stop reached standstill: SAFE_STOP -> STOPPED.
  bool standstill(double t_s, double speed_mps, double threshold_mps, SupervisorEventRing& events) noexcept;

  Mode mode() const noexcept { return mode_; }
  Mode nominal() const noexcept { return nominal_; }
  const char* reason() const noexcept { return reason_; }
  double since_s() const noexcept { return since_s_; }

 private:
  struct Cause {
    const char* reason = "";
    const char* monitor = "";
    const FaultRecord* record = nullptr;
    int fault = -1;
    double value = 0.0;      // for causes without a fault record
    double threshold = 0.0;
  };
  void transition(double t_s, Mode to, const Cause& cause, SupervisorEventRing& events) noexcept;
  void refuse(double t_s, const char* reason, const Cause& cause, SupervisorEventRing& events) const noexcept;

  Mode nominal_;
  bool resume_required_;
  Mode mode_ = Mode::kIdle;
  const char* reason_ = "";
  double since_s_ = 0.0;
  bool operator_stop_ = false;  // latched until a resume
  bool path_stop_ = false;      // likewise
};

}  // namespace hitch::supervisor
