#include "supervisor/fault_table.hpp"

namespace hitch::supervisor {

Mode requested_mode(FaultAction action, Mode current) noexcept {
  switch (action) {
    case FaultAction::kReport: return Mode::kIdle;
    case FaultAction::kDecentralized: return Mode::kDecentralized;
    case FaultAction::kEscalate:
      return more_severe(current, Mode::kCentralized) ? Mode::kSafeStop : Mode::kDecentralized;
    case FaultAction::kSafeStop: return Mode::kSafeStop;
    case FaultAction::kStop: return Mode::kStopped;
  }
  return Mode::kSafeStop;
}

void FaultTable::emit(SupervisorEventKind kind, int index, double t_s, Mode mode, const char* reason,
                      SupervisorEventRing& events, const char* subject) const noexcept {
  const FaultRecord& r = records_[static_cast<std::size_t>(index)];
  const auto fault = static_cast<Fault>(index);
  SupervisorEvent e{};  // zeroed: its padding is the same in every run (a record compares bit for bit)
  e.kind = kind;
  e.t_s = t_s;
  e.from = mode;
  e.to = mode;
  e.has_fault = true;
  e.fault = fault;
  e.reason = reason;
  e.monitor = monitor_name(fault);
  e.subject = subject != nullptr ? subject : r.onset.subject;
  e.action = r.onset.action;
  e.value = r.onset.value;
  e.threshold = r.onset.threshold;
  events.push(e);
}

void FaultTable::raise_new_subjects(FaultRecord& r, const FaultReport& report, int index, double t_s, Mode mode,
                                    SupervisorEventRing& events) const noexcept {
  for (int s = 0; s < report.subject_count; ++s) {
    const char* subject = report.subjects[static_cast<std::size_t>(s)];
    bool raised = false;
    for (int k = 0; k < r.raised_count && !raised; ++k) {
      raised = FaultReporter::same_subject(r.raised_subjects[static_cast<std::size_t>(k)], subject);
    }
    if (raised || r.raised_count >= kMaxFaultSubjects) continue;
    r.raised_subjects[static_cast<std::size_t>(r.raised_count++)] = subject;
    emit(SupervisorEventKind::kFaultRaised, index, t_s, mode, to_string(static_cast<Fault>(index)), events, subject);
  }
}

void FaultTable::update(const FaultReporter& reports, double t_s, Mode mode, bool acknowledge,
                        SupervisorEventRing& events) noexcept {
  request_ = Mode::kIdle;
  cause_ = -1;
  speed_limit_mps_ = kNoLimit;
  const double dt_s = started_ ? t_s - last_t_s_ : 0.0;
  started_ = true;
  last_t_s_ = t_s;
  bool refused_ack = false;
  for (int i = 0; i < kFaultCount; ++i) {
    FaultRecord& r = records_[static_cast<std::size_t>(i)];
    const FaultReport& report = reports.at(i);
    const Fault fault = static_cast<Fault>(i);
    if (report.active) {
      const bool onset = !r.active;
      if (onset) {
        // A new onset: a fault still held keeps its response and request if they are stricter.
        r.response = r.held ? stricter(r.response, report.response) : report.response;
        r.onset_s = t_s;
        r.onset = report;
        if (!r.held) r.active_s = 0.0;
        r.active = true;
        r.raised_count = 0;
      } else {
        r.response = stricter(r.response, report.response);
        r.active_s += dt_s;
      }
      r.rode_through = r.active_s >= r.response.ride_through_s;
      const Mode wanted = requested_mode(r.response.action_after(r.active_s), mode);
      r.request = onset && !r.held ? wanted : most_severe(r.request, wanted);
      if (r.response.latching && !more_severe(Mode::kSafeStop, r.request)) r.latched = true;
      raise_new_subjects(r, report, i, t_s, mode, events);
      r.last_active_s = t_s;
    } else if (r.active) {
      r.active = false;
      emit(SupervisorEventKind::kFaultCleared, i, t_s, mode, to_string(fault), events);
    }
    if (acknowledge && r.latched) {
      if (r.active) {
        refused_ack = true;
      } else {
        r.latched = false;
        emit(SupervisorEventKind::kFaultReleased, i, t_s, mode, "acknowledged", events);
      }
    }
    const bool was_held = r.held;
    r.held = r.active || r.latched || (was_held && t_s - r.last_active_s < r.response.hold_or(config_.hold_s));
    if (!r.held) {
      if (was_held) emit(SupervisorEventKind::kFaultReleased, i, t_s, mode, "cleared", events);
      continue;
    }
    if (r.response.speed_limit_mps < speed_limit_mps_) speed_limit_mps_ = r.response.speed_limit_mps;
    if (more_severe(r.request, request_) ||
        (r.request == request_ && cause_ >= 0 && r.onset_s > records_[static_cast<std::size_t>(cause_)].onset_s)) {
      request_ = r.request;
      cause_ = i;
    }
  }
  if (refused_ack) {
    SupervisorEvent e{};  // zeroed: its padding is the same in every run (a record compares bit for bit)
    e.kind = SupervisorEventKind::kRequestRefused;
    e.t_s = t_s;
    e.from = mode;
    e.to = mode;
    e.reason = "acknowledge_refused";
    e.monitor = "operator";
    events.push(e);
  }
}

FaultSet FaultTable::active() const noexcept {
  FaultSet set;
  for (int i = 0; i < kFaultCount; ++i) set[static_cast<std::size_t>(i)] = records_[static_cast<std::size_t>(i)].active;
  return set;
}
FaultSet FaultTable::held() const noexcept {
  FaultSet set;
  for (int i = 0; i < kFaultCount; ++i) set[static_cast<std::size_t>(i)] = records_[static_cast<std::size_t>(i)].held;
  return set;
}
FaultSet FaultTable::latched() const noexcept {
  FaultSet set;
  for (int i = 0; i < kFaultCount; ++i) set[static_cast<std::size_t>(i)] = records_[static_cast<std::size_t>(i)].latched;
  return set;
}

}  // namespace hitch::supervisor
