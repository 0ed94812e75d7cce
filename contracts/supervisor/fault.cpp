#include "contracts/supervisor/fault.hpp"

#include <array>
#include <cstring>

namespace hitch::supervisor {
namespace {

struct FaultInfo {
  const char* name;
  const char* monitor;
};

// Indexed by Fault; the static_assert below keeps it in step with the enum.
constexpr std::array<FaultInfo, kFaultCount> kFaults{{
    {"gps_dropout", "gps_monitor"},
    {"gps_lost", "gps_monitor"},
    {"gps_degraded", "gps_monitor"},
    {"gps_jump", "gps_monitor"},
    {"position_uncertainty", "gps_monitor"},
    {"estimator_failed", "estimator_monitor"},
    {"solver_overrun", "solver_monitor"},
    {"solver_status", "solver_monitor"},
    {"non_finite_input", "input_monitor"},
    {"command_out_of_bounds", "constraint_monitor"},
    {"actuator_mismatch", "actuator_monitor"},
    {"jackknife", "constraint_monitor"},
    {"tracking_warning", "tracking_monitor"},
    {"tracking_corridor", "tracking_monitor"},
    {"overspeed", "constraint_monitor"},
    {"sensor_stuck", "stuck_sensor_monitor"},
    {"watchdog", "health_monitor"},
    {"component_error", "health_monitor"},
    {"stale_input", "health_monitor"},
    {"health_missing", "health_monitor"},
    {"can_bus_off", "can_monitor"},
    {"can_message_lost", "can_monitor"},
    {"can_corrupt", "can_monitor"},
    {"actuator_holding", "actuator_monitor"},
    {"can_error_passive", "can_monitor"},
    {"can_send_refused", "can_monitor"},
    {"can_link_down", "can_monitor"},
    {"estimator_prior_reset", "estimator_monitor"},
}};
static_assert(index_of(Fault::kEstimatorPriorReset) + 1 == kFaultCount);

constexpr std::array<const char*, kFaultActionCount> kActions{
    "report", "decentralized", "escalate", "safe_stop", "stop"};

bool valid(Fault fault) noexcept { return index_of(fault) >= 0 && index_of(fault) < kFaultCount; }

}  // namespace

const char* to_string(Fault fault) noexcept { return valid(fault) ? kFaults[index_of(fault)].name : "unknown"; }
const char* monitor_name(Fault fault) noexcept { return valid(fault) ? kFaults[index_of(fault)].monitor : "unknown"; }

const char* to_string(FaultAction action) noexcept {
  const auto i = static_cast<std::size_t>(action);
  return i < kActions.size() ? kActions[i] : "unknown";
}

bool parse_fault(const char* name, Fault& fault) noexcept {
  for (int i = 0; i < kFaultCount; ++i) {
    if (std::strcmp(name, kFaults[static_cast<std::size_t>(i)].name) == 0) {
      fault = static_cast<Fault>(i);
      return true;
    }
  }
  return false;
}

bool parse_fault_action(const char* name, FaultAction& action) noexcept {
  for (std::size_t i = 0; i < kActions.size(); ++i) {
    if (std::strcmp(name, kActions[i]) == 0) {
      action = static_cast<FaultAction>(i);
      return true;
    }
  }
  return false;
}

}  // namespace hitch::supervisor
