#include "app/vehicle_graph/operator_request.hpp"

#include <cstring>

#include "components/operator/command_auth.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::vehicle_graph {

const char* operator_request(const hitch_msg_OperatorCommand& command, supervisor::OperatorInput& out) noexcept {
  out = {};
  switch (operator_io::raw_kind(command)) {
    case hitch_msg_COMMAND_ENGAGE: out.engage = true; return "";
    case hitch_msg_COMMAND_RESUME: out.resume = true; return "";
    case hitch_msg_COMMAND_ACKNOWLEDGE: out.acknowledge = true; return "";
    case hitch_msg_COMMAND_STOP: out.stop = true; return "";
    case hitch_msg_COMMAND_REQUEST_MODE: break;
    default: return "unknown command";
  }
  for (const supervisor::Mode mode :
       {supervisor::Mode::kCooperative, supervisor::Mode::kCentralized, supervisor::Mode::kDecentralized}) {
    if (std::strncmp(command.mode, supervisor::to_string(mode), sizeof(command.mode)) == 0) {
      out.nominal_mode = mode;
      return "";
    }
  }
  return "not a mode the operator may choose (COOPERATIVE, CENTRALIZED, DECENTRALIZED)";
}

void merge_request(supervisor::OperatorInput& pending, const supervisor::OperatorInput& later) noexcept {
  pending.engage = pending.engage || later.engage;
  pending.resume = pending.resume || later.resume;
  pending.acknowledge = pending.acknowledge || later.acknowledge;
  pending.stop = pending.stop || later.stop;
  if (later.nominal_mode != supervisor::Mode::kIdle) pending.nominal_mode = later.nominal_mode;
}

}  // namespace hitch::vehicle_graph
