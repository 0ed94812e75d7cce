#pragma once
// What schemas/distributed.idl can carry: a horizon of at most kDistributedMaxNodes - 1
// intervals. Both sides refuse a longer one at creation, with the same message.
#include <cstdint>
#include <string>

#include "components/nmpc/nmpc_config.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::distributed {

constexpr std::uint16_t kMaxPlanSteps = hitch_msg_kDistributedMaxNodes - 1;

inline bool horizon_fits_messages(const nmpc::NmpcConfig& config, std::string& error) {
  if (config.intervals <= kMaxPlanSteps) return true;
  error = "distributed: horizon of " + std::to_string(config.intervals) + " intervals exceeds the message's " +
          std::to_string(kMaxPlanSteps);
  return false;
}

}  // namespace hitch::distributed
