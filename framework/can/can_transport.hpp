#pragma once
// One interface for every CAN backend (SocketCAN, the userspace broker bus, the in-process
// lockstep bus). The framework knows CAN frames (`struct can_frame` from <linux/can.h>) and
// bus errors, never what the frames mean: that is the DBC's business (components/can_bus).
#include <linux/can.h>

#include <cstdint>

#include "framework/can/can_error_frame.hpp"

namespace hitch::can {

enum class CanIoStatus : std::uint8_t {
  kOk,            // a frame was sent, or a data frame was received into CanReceived::frame
  kWouldBlock,    // nothing to receive now / the transmit queue is full: try again later
  kBusError,      // an error frame was received; CanReceived::error holds it decoded
  kBusOff,        // send refused: this node is bus-off until the controller restarts
  kInvalidFrame,  // send refused: the frame is malformed (dlc > 8, id beyond its format)
  kClosed,        // the peer (broker) closed the connection
  kIoError,       // the operating system reported an error (errno kept by the backend)
};

const char* to_string(CanIoStatus status) noexcept;

struct CanReceived {
  can_frame frame{};
  std::int64_t timestamp_ns = 0;  // receive time: kernel timestamp, or the bus's own clock
  CanErrorReport error{};         // meaningful when receive() returned kBusError
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  // Never blocks, never allocates, never throws.
  virtual CanIoStatus send(const can_frame& frame) noexcept = 0;
  virtual CanIoStatus receive(CanReceived& out) noexcept = 0;
  // Error-active, warning, passive or bus-off, from the error frames received so far.
  virtual CanBusState bus_state() const noexcept = 0;
};

// True when the frame can go on a classic CAN bus: dlc <= 8, id within its 11/29-bit format,
// not an error frame.
bool is_valid_data_frame(const can_frame& frame) noexcept;

}  // namespace hitch::can
