#pragma once
// What the monitors detect. Each fault has a monitor that raises it, a default action and
// whether it latches (clears only on operator acknowledgement). Which injected HIL fault a
// supervisor fault detects is the HIL judge's knowledge (hil/run/fault_judge.hpp).
#include <bitset>
#include <cstdint>

namespace hitch::supervisor {

enum class Fault : std::uint8_t {
  kGpsDropout = 0,       // fix age over gps.dropout_s (per antenna)
  kGpsLost,              // fix age over gps.lost_s
  kGpsDegraded,          // GGA quality below gps.min_quality for gps.degraded_s
  kGpsJump,              // the estimator rejected a fix as a jump
  kPositionUncertainty,  // estimated position drms over gps.max_position_drms_m
  kEstimatorFailed,      // estimator status not ok (after initialisation) for estimator.max_bad_s
  kSolverOverrun,        // deadline overruns (or timeouts) m of n samples (per solver)
  kSolverStatus,         // a non-success solve status (non-finite, infeasible; max-iter m of n)
  kNonFiniteInput,       // a NaN or Inf in any input the supervisor reads
  kCommandOutOfBounds,   // a steering command beyond its bound (it is clamped)
  kActuatorMismatch,     // measured steering far from its command (per axle): actuator fault
  kJackknife,            // |hitch angle| beyond its limit
  kTrackingWarning,      // tracking error in the warning band
  kTrackingCorridor,     // tracking error beyond the corridor
  kOverspeed,            // measured speed above the mode's limit
  kSensorStuck,          // a measurement disagrees with what the estimate implies, or froze
  kWatchdog,             // a component's heartbeat stopped (per component)
  kComponentError,       // a component reported an error
  kStaleInput,           // a component's newest input is older than its maximum age
  kHealthMissing,        // no health input for a configured component: itself a fault
  kCanBusOff,            // the CAN controller is bus-off
  kCanMessageLost,       // a needed CAN message is older than its maximum age
  kCanCorrupt,           // counter or checksum failures of a needed message in a window
  kActuatorHolding,      // an actuator's ECU holds and brakes (it got no command for 200 ms)
  kCanErrorPassive,      // the CAN controller is error-passive
  kCanSendRefused,       // command sends refused in a row: the actuators get nothing
  kCanLinkDown,          // the CAN interface is down or gone
  kEstimatorPriorReset,  // the estimator restarted its arrival cost from the start covariance
};
inline constexpr int kFaultCount = 28;

using FaultSet = std::bitset<kFaultCount>;

// What a fault requests while it is held. kReport changes no mode (an event only);
// kEscalate requests DECENTRALIZED from a nominal mode and SAFE_STOP from DECENTRALIZED.
enum class FaultAction : std::uint8_t { kReport = 0, kDecentralized, kEscalate, kSafeStop, kStop };
inline constexpr int kFaultActionCount = 5;

constexpr int index_of(Fault fault) noexcept { return static_cast<int>(fault); }

const char* to_string(Fault fault) noexcept;          // "gps_dropout", ...
const char* monitor_name(Fault fault) noexcept;       // "gps_monitor", ...
const char* to_string(FaultAction action) noexcept;   // "report", "decentralized", ...
bool parse_fault(const char* name, Fault& fault) noexcept;
bool parse_fault_action(const char* name, FaultAction& action) noexcept;

}  // namespace hitch::supervisor
