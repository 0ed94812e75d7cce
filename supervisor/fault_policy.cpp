#include "supervisor/fault_policy.hpp"

#include <algorithm>
#include <cstring>

namespace hitch::supervisor {

bool requests_stop(FaultAction action) noexcept {
  return action == FaultAction::kSafeStop || action == FaultAction::kStop;
}

bool FaultResponse::rides_through_at(double active_s) const noexcept { return !requests_stop(action_after(active_s)); }

namespace {

FaultAction severer(FaultAction a, FaultAction b) noexcept {
  return static_cast<int>(a) >= static_cast<int>(b) ? a : b;
}

}  // namespace

FaultResponse stricter(const FaultResponse& a, const FaultResponse& b) noexcept {
  FaultResponse out;
  out.action = severer(a.action, b.action);
  out.ride_through_s = std::min(a.ride_through_s, b.ride_through_s);
  out.then = severer(a.then, b.then);
  out.latching = a.latching || b.latching;
  out.hold_s = std::isnan(a.hold_s) ? b.hold_s : std::isnan(b.hold_s) ? a.hold_s : std::max(a.hold_s, b.hold_s);
  out.speed_limit_mps = std::min(a.speed_limit_mps, b.speed_limit_mps);
  return out;
}

const FaultResponse& FaultPolicy::for_subject(const char* subject) const noexcept {
  if (subject != nullptr) {
    for (const SubjectPolicy& s : subjects) {
      if (std::strcmp(s.subject.c_str(), subject) == 0) return s.response;
    }
  }
  return *this;
}

}  // namespace hitch::supervisor
