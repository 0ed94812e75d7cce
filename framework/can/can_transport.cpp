#include "framework/can/can_transport.hpp"

#include "framework/can/can_frame_compat.hpp"

namespace hitch::can {

const char* to_string(CanIoStatus status) noexcept {
  switch (status) {
    case CanIoStatus::kOk: return "ok";
    case CanIoStatus::kWouldBlock: return "would_block";
    case CanIoStatus::kBusError: return "bus_error";
    case CanIoStatus::kBusOff: return "bus_off";
    case CanIoStatus::kInvalidFrame: return "invalid_frame";
    case CanIoStatus::kClosed: return "closed";
    case CanIoStatus::kIoError: return "io_error";
    case CanIoStatus::kLinkDown: return "link_down";
  }
  return "unknown";
}

bool is_valid_data_frame(const can_frame& frame) noexcept {
  if (is_error_frame(frame)) return false;
  if (frame_length(frame) > CAN_MAX_DLEN) return false;
  if ((frame.can_id & CAN_EFF_FLAG) != 0) return (frame.can_id & ~(CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG)) == 0;
  return (frame.can_id & ~(CAN_SFF_MASK | CAN_RTR_FLAG)) == 0;
}

}  // namespace hitch::can
