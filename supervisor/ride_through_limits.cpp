#include "supervisor/ride_through_limits.hpp"

#include <array>
#include <cstring>

#include "supervisor/supervisor_config.hpp"

namespace hitch::supervisor {
namespace {

// The contract's may-stop column, where it bounds what may be ridden through. Times allow one
// sensor frame and one tick beyond the contract's figure (a 1 s NaN burst is seen for up to
// 1 s + 20 ms); the bus-off limit is the actuators' own: their ECUs hold and brake 200 ms after
// their last command, so riding through longer would be driving on held actuators.
constexpr std::array<RideThroughLimit, 10> kLimits{{
    {Fault::kActuatorMismatch, nullptr, 0.0, "actuator_stuck must always end in a safe stop"},
    {Fault::kSensorStuck, "tractor_steering", 0.0, "a stuck steering sensor may stop, it is not ridden through"},
    {Fault::kSensorStuck, "trailer_steering", 0.0, "a stuck steering sensor may stop, it is not ridden through"},
    {Fault::kNonFiniteInput, nullptr, 1.1, "nan rides through one signal for up to 1 s"},
    {Fault::kCanBusOff, nullptr, 0.2, "can_bus_off rides through up to 0.15 s; the actuators hold and brake after 0.2 s"},
    {Fault::kCanSendRefused, nullptr, 0.2, "commands refused: the actuators hold and brake after 0.2 s"},
    {Fault::kSolverOverrun, "estimator", 3.5, "an estimator overrun rides through up to 3 s (and its window drains 0.4 s)"},
    {Fault::kWatchdog, "controller", 1.5,
     "a crashed controller rides through while it is restarted; meanwhile the last references drive"},
    {Fault::kWatchdog, "estimator", 0.0, "a crashed estimator may stop, it is not ridden through"},
    {Fault::kWatchdog, "lowlevel", 0.0, "a crashed low-level loop may stop, it is not ridden through"},
}};

// Subjects the monitors name besides configured components and CAN messages.
constexpr std::array<const char*, 17> kKnownSubjects{
    "tractor", "trailer", "centralized", "estimator", "hitch_angle", "speed", "tractor_steering",
    "trailer_steering", "speed_valve", "can", "heartbeat", "tractor_steering_cmd", "trailer_steering_cmd",
    "speed_setpoint", "controller", "lowlevel", "restart_budget"};

bool known_subject(const SupervisorConfig& c, const std::string& subject) {
  for (const char* s : kKnownSubjects) {
    if (subject == s) return true;
  }
  for (const auto& component : c.health.components) {
    if (subject == component.name) return true;
  }
  for (const auto& message : c.can.messages) {
    if (subject == message.name) return true;
  }
  return false;
}

std::string seconds(double s) {
  std::string text = std::to_string(s);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

// Form of one response; `key` is its YAML path ("faults.gps_dropout").
std::string check_form(const FaultResponse& r, const std::string& key) {
  if (!std::isnan(r.hold_s) && !(r.hold_s >= 0.0 && std::isfinite(r.hold_s))) {
    return key + ".hold_s: must be >= 0 (a fault is released that long after it cleared)";
  }
  if (std::isnan(r.ride_through_s) || r.ride_through_s < 0.0) return key + ".ride_through_s: must be >= 0";
  if (!(r.speed_limit_mps > 0.0)) return key + ".speed_limit_mps: must be > 0";
  if (static_cast<int>(r.action) >= kFaultActionCount || static_cast<int>(r.then) >= kFaultActionCount) {
    return key + ".action: unknown action";
  }
  if (std::isfinite(r.ride_through_s) && static_cast<int>(r.then) < static_cast<int>(r.action)) {
    return key + ".then: must be at least as severe as action (" + to_string(r.action) + ")";
  }
  const FaultAction worst = r.worst_action();
  if (r.latching && !requests_stop(worst) && worst != FaultAction::kEscalate) {
    return key + ".latching: only a fault that stops may latch; one that rides through recovers by itself";
  }
  return {};
}

std::string check_limit(const RideThroughLimit& limit, const FaultResponse& r, const std::string& key) {
  const double ride_s = ride_through_time_s(r);
  if (ride_s <= limit.max_s + 1e-9) return {};
  if (limit.max_s <= 0.0) return key + ".action: must be safe_stop or stop from the onset (" + limit.contract + ")";
  return key + ".ride_through_s: rides through " + (std::isfinite(ride_s) ? seconds(ride_s) + " s" : "for ever") +
         ", beyond the availability contract's " + seconds(limit.max_s) + " s (" + limit.contract +
         "); give a stop as `then` within it";
}

}  // namespace

std::span<const RideThroughLimit> ride_through_limits() noexcept { return kLimits; }

double ride_through_time_s(const FaultResponse& r) noexcept {
  if (requests_stop(r.action)) return 0.0;
  if (requests_stop(r.then) && std::isfinite(r.ride_through_s)) return r.ride_through_s;
  return kNoLimit;
}

std::string check_fault_policies(const SupervisorConfig& c) {
  // The contract first: a policy that rides a must-stop fault through is refused for that.
  for (const RideThroughLimit& limit : kLimits) {
    const FaultPolicy& policy = c.faults[static_cast<std::size_t>(index_of(limit.fault))];
    const std::string key = std::string("faults.") + to_string(limit.fault);
    if (limit.subject == nullptr) {
      if (std::string e = check_limit(limit, policy, key); !e.empty()) return e;
      for (const SubjectPolicy& subject : policy.subjects) {
        if (std::string e = check_limit(limit, subject.response, key + ".subjects." + subject.subject); !e.empty()) {
          return e;
        }
      }
    } else {
      const FaultResponse& r = policy.for_subject(limit.subject);
      const std::string at = &r == &policy ? key : key + ".subjects." + limit.subject;
      if (std::string e = check_limit(limit, r, at); !e.empty()) return e;
    }
  }
  for (int i = 0; i < kFaultCount; ++i) {
    const FaultPolicy& policy = c.faults[static_cast<std::size_t>(i)];
    const std::string key = std::string("faults.") + to_string(static_cast<Fault>(i));
    if (std::string e = check_form(policy, key); !e.empty()) return e;
    for (std::size_t s = 0; s < policy.subjects.size(); ++s) {
      const SubjectPolicy& subject = policy.subjects[s];
      const std::string subject_key = key + ".subjects." + subject.subject;
      if (!known_subject(c, subject.subject)) {
        return subject_key + ": no monitor names this subject (a sensor, antenna, solver, component or message)";
      }
      for (std::size_t t = 0; t < s; ++t) {
        if (policy.subjects[t].subject == subject.subject) return subject_key + ": given twice";
      }
      if (std::string e = check_form(subject.response, subject_key); !e.empty()) return e;
    }
  }
  return {};
}

}  // namespace hitch::supervisor
