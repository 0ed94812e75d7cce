#pragma once
// What an accepted operator command asks of the vehicle's supervisor (docs/supervisor.md):
// engage, resume, acknowledge and stop set their flag of supervisor::OperatorInput; `mode NAME`
// sets the nominal mode. Only the tracking modes (COOPERATIVE, CENTRALIZED, DECENTRALIZED) can
// be chosen that way: IDLE, SAFE_STOP and STOPPED are the supervisor's to enter (stop asks for
// SAFE_STOP), so a request for them is refused with a reason, never dropped silently.
#include "operator_command.h"
#include "supervisor/supervisor_inputs.hpp"

namespace hitch::vehicle_graph {

// Fills out from a command the verifier accepted; returns "" or why it cannot be applied.
const char* operator_request(const hitch_msg_OperatorCommand& command, supervisor::OperatorInput& out) noexcept;

// Requests taken in one tick, as one: the flags add up, the later nominal mode wins.
void merge_request(supervisor::OperatorInput& pending, const supervisor::OperatorInput& later) noexcept;

}  // namespace hitch::vehicle_graph
