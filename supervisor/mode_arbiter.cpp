#include "supervisor/mode_arbiter.hpp"

namespace hitch::supervisor {

void ModeArbiter::transition(double t_s, Mode to, const Cause& cause, SupervisorEventRing& events) noexcept {
  SupervisorEvent e{};  // zeroed: its padding is the same in every run (a record compares bit for bit)
  e.kind = SupervisorEventKind::kModeChange;
  e.t_s = t_s;
  e.from = mode_;
  e.to = to;
  e.reason = cause.reason;
  e.monitor = cause.monitor;
  if (cause.record != nullptr) {
    e.has_fault = true;
    e.fault = static_cast<Fault>(cause.fault);
    e.subject = cause.record->onset.subject;
    e.action = cause.record->onset.action;
    e.value = cause.record->onset.value;
    e.threshold = cause.record->onset.threshold;
  } else {
    e.value = cause.value;
    e.threshold = cause.threshold;
  }
  events.push(e);
  mode_ = to;
  reason_ = cause.reason;
  since_s_ = t_s;
}

void ModeArbiter::refuse(double t_s, const char* reason, const Cause& cause, SupervisorEventRing& events) const noexcept {
  SupervisorEvent e{};  // zeroed: its padding is the same in every run (a record compares bit for bit)
  e.kind = SupervisorEventKind::kRequestRefused;
  e.t_s = t_s;
  e.from = mode_;
  e.to = mode_;
  e.reason = reason;
  e.monitor = "operator";
  if (cause.record != nullptr) {
    e.has_fault = true;
    e.fault = static_cast<Fault>(cause.fault);
    e.subject = cause.record->onset.subject;
    e.value = cause.record->onset.value;
    e.threshold = cause.record->onset.threshold;
  }
  events.push(e);
}

bool ModeArbiter::step(double t_s, const OperatorInput& op, const FaultTable& faults,
                       SupervisorEventRing& events) noexcept {
  const Mode before = mode_;
  if (op.nominal_mode == Mode::kCooperative || op.nominal_mode == Mode::kCentralized ||
      op.nominal_mode == Mode::kDecentralized) {
    nominal_ = op.nominal_mode;
  }
  const bool leaving_allowed = op.resume || !resume_required_;
  if (op.resume) {
    operator_stop_ = false;
    path_stop_ = false;
  }
  if (op.stop && mode_ != Mode::kIdle) operator_stop_ = true;
  if (op.path_complete && mode_ != Mode::kIdle) path_stop_ = true;

  // The most severe request and its cause.
  Mode request = faults.request();
  Cause cause;
  if (faults.cause() >= 0) {
    cause.fault = faults.cause();
    cause.record = &faults.record(cause.fault);
    cause.reason = to_string(static_cast<Fault>(cause.fault));
    cause.monitor = monitor_name(static_cast<Fault>(cause.fault));
  }
  if ((operator_stop_ || path_stop_) && more_severe(Mode::kSafeStop, request)) {
    request = Mode::kSafeStop;
    cause = Cause{operator_stop_ ? "operator_stop" : "path_complete", operator_stop_ ? "operator" : "reference"};
  }

  switch (mode_) {
    case Mode::kIdle:
      if (op.engage) {
        if (!more_severe(Mode::kSafeStop, request)) {
          refuse(t_s, "engage_refused", cause, events);
        } else {
          const Mode to = most_severe(nominal_, request);
          transition(t_s, to, to == nominal_ ? Cause{"engaged", "operator"} : cause, events);
        }
      }
      break;
    case Mode::kCooperative:
    case Mode::kCentralized:
    case Mode::kDecentralized: {
      const Mode to = most_severe(nominal_, request);
      if (to != mode_) {
        const bool worse = more_severe(to, mode_) && to != nominal_;
        transition(t_s, to, worse ? cause : Cause{op.nominal_mode == to ? "operator_mode" : "recovered", "supervisor"},
                   events);
      }
      break;
    }
    case Mode::kSafeStop:
    case Mode::kStopped:
      if (mode_ == Mode::kSafeStop && request == Mode::kStopped) {
        transition(t_s, Mode::kStopped, cause, events);
      } else if (more_severe(Mode::kSafeStop, request) && leaving_allowed) {
        transition(t_s, most_severe(nominal_, request), Cause{op.resume ? "resumed" : "recovered", "operator"}, events);
      } else if (op.resume) {
        refuse(t_s, "resume_refused", cause, events);
      }
      break;
  }
  return mode_ != before;
}

bool ModeArbiter::standstill(double t_s, double speed_mps, double threshold_mps, SupervisorEventRing& events) noexcept {
  if (mode_ != Mode::kSafeStop) return false;
  // hil-interface.md: the stop at the path's end is STOPPED with reason path_complete; a stop
  // for a fault or an operator stop ends as standstill.
  const bool path_end = path_stop_ && !operator_stop_;
  Cause cause{path_end ? "path_complete" : "standstill", path_end ? "reference" : "safe_stop_controller"};
  cause.value = speed_mps;
  cause.threshold = threshold_mps;
  transition(t_s, Mode::kStopped, cause, events);
  return true;
}

}  // namespace hitch::supervisor
