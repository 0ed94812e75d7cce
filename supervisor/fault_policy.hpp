#pragma once
// How the supervisor responds to a fault: the policy as data (ros2_control's habit: fallbacks in
// the configuration, not in the code). A fault requests `action` while it is active; active
// longer than `ride_through_s` it requests `then` instead (a NaN burst rides through in
// DECENTRALIZED for up to 1 s, then stops). While held it caps the tracking speed at
// `speed_limit_mps`. Once cleared it is released after its own `hold_s`. Only a fault whose
// request is a stop may latch (clear on an operator acknowledgement): a fault the vehicle rides
// through recovers by itself. A subject (a sensor, a solver) may have a response of its own: a
// stuck hitch-angle sensor rides through on the estimate, a stuck steering sensor stops.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "contracts/supervisor/fault.hpp"

namespace hitch::supervisor {

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();
inline constexpr double kInheritHold = std::numeric_limits<double>::quiet_NaN();

struct FaultResponse {
  FaultAction action = FaultAction::kSafeStop;  // while active, up to ride_through_s
  double ride_through_s = kNoLimit;             // active longer than this: `then`
  FaultAction then = FaultAction::kSafeStop;
  bool latching = false;                        // a stop it requested clears only on acknowledgement
  double hold_s = kInheritHold;                 // released this long after clearing; NaN: SupervisorConfig::hold_s
  double speed_limit_mps = kNoLimit;            // tracking speed cap while held

  // The action in force `active_s` after the onset.
  FaultAction action_after(double active_s) const noexcept { return active_s >= ride_through_s ? then : action; }
  // The most severe action it can ever request.
  FaultAction worst_action() const noexcept {
    return std::isfinite(ride_through_s) && static_cast<int>(then) > static_cast<int>(action) ? then : action;
  }
  bool rides_through_at(double active_s) const noexcept;  // its action then requests no stop
  double hold_or(double fallback_s) const noexcept { return std::isnan(hold_s) ? fallback_s : hold_s; }
};

// Two responses to one fault at once (two subjects in one tick, a new onset while held): the
// stricter of each field.
FaultResponse stricter(const FaultResponse& a, const FaultResponse& b) noexcept;
bool requests_stop(FaultAction action) noexcept;  // safe_stop or stop

struct SubjectPolicy {
  std::string subject;  // as the monitor names it: "hitch_angle", "estimator", ...
  FaultResponse response;
};

struct FaultPolicy : FaultResponse {
  std::vector<SubjectPolicy> subjects;  // responses of their own, by subject
  // The subject's response, or the fault's. Never allocates.
  const FaultResponse& for_subject(const char* subject) const noexcept;
};

}  // namespace hitch::supervisor
