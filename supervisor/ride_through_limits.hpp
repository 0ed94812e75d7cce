#pragma once
// The availability contract (docs/hil-interface.md, "Availability") as limits on the fault
// policy: for each fault (or subject) the contract lets hitch stop after, the longest the policy
// may keep it riding through, i.e. active without requesting a stop. A policy beyond one is
// refused at load, as is a malformed one (a negative hold time, a `then` milder than the action,
// a latch on a fault that never stops, an unknown subject).
#include <span>
#include <string>

#include "supervisor/fault_policy.hpp"

namespace hitch::supervisor {

struct SupervisorConfig;

struct RideThroughLimit {
  Fault fault;
  const char* subject;    // nullptr: every subject of the fault
  double max_s;           // 0: it must request a stop from its onset
  const char* contract;   // what the contract says, for the error message
};

std::span<const RideThroughLimit> ride_through_limits() noexcept;

// How long the response rides through (requests no stop): 0 when its action stops, its
// ride_through_s when `then` stops, kNoLimit when it never stops.
double ride_through_time_s(const FaultResponse& response) noexcept;

// Empty when every policy is well formed and within the contract; else
// "faults.<fault>[.subjects.<subject>].<key>: <message>" for the first problem.
std::string check_fault_policies(const SupervisorConfig& config);

}  // namespace hitch::supervisor
