#pragma once
// What the supervisor decides each tick and the vehicle graph publishes: the mode and its
// controller set, the clamped steering commands, the safe stop's profile, the responses to
// ridden-through sensor faults, the faults held, and the newest safe stop's figures. The
// actuator output, the telemetry and the HIL's judge and recorder read it.
#include <cmath>
#include <cstddef>
#include <limits>

#include "contracts/controller_set.hpp"
#include "contracts/supervisor/fault.hpp"
#include "contracts/supervisor/mode.hpp"
#include "contracts/supervisor/safe_stop_profile.hpp"

namespace hitch::supervisor {

// Which controllers the mode runs: the shared contract's one mapping.
using contracts::ControllerSet;
using contracts::controller_set_of;
using contracts::to_string;

inline constexpr double kNotYet = std::numeric_limits<double>::quiet_NaN();

struct SupervisorOutput {
  Mode mode = Mode::kIdle;
  ControllerSet controllers = ControllerSet::kNone;
  const char* reason = "";        // why the current mode was entered
  double mode_since_s = 0.0;
  double speed_limit_mps = 0.0;   // the tracking controllers' speed must stay under this
  bool estimate_valid = false;

  // Tracking modes: the active controller's steering commands, clamped to their bounds and
  // replaced by the last finite command if not finite (commands_clamped says it happened).
  double tractor_steering_cmd_rad = 0.0;
  double trailer_steering_cmd_rad = 0.0;
  bool commands_clamped = false;

  // SAFE_STOP and STOPPED: the stop's speed profile instead of the tracking controllers'; the
  // safe-stop controller (components/safe_stop) steers in SAFE_STOP, and in STOPPED the
  // steering is held where the last command left it.
  bool safe_stop_active = false;
  SafeStopProfile safe_stop;
  bool speed_valve_closed = false;  // STOPPED (and IDLE)

  // The response to a stuck hitch-angle or speed sensor that the policy rides through (the
  // monitors still judge the raw reading: detection and response are separate): while
  // sensor_stuck is held for it, the vehicle drops the reading and takes the signal from the
  // estimate (the hitch angle from the two antennas' yaws; the speed as estimated_speed_mps).
  bool hitch_angle_from_estimate = false;
  bool speed_from_estimate = false;
  double estimated_speed_mps = kNotYet;  // the wheel speed the estimate implies (GPS ground speed / mu)

  FaultSet active_faults;   // causes present this tick
  FaultSet held_faults;     // active, still within hold_s of clearing, or latched
  FaultSet latched_faults;  // waiting for an operator acknowledgement

  // The newest safe stop: NaN until it happened (summary.json's safety block).
  double stop_requested_at_s = kNotYet;
  double stop_request_speed_mps = kNotYet;
  double standstill_at_s = kNotYet;
  double stop_distance_m = kNotYet;  // travelled from the request to standstill (so far)
  std::size_t events_dropped = 0;
};

}  // namespace hitch::supervisor
