#pragma once
// One interface for every CAN backend (SocketCAN, the userspace broker bus, the in-process
// lockstep bus). The framework knows CAN frames (`struct can_frame` from <linux/can.h>) and
// bus errors, never what the frames mean: that is the DBC's business (components/can_bus).
#include <linux/can.h>

#include <cstdint>

#include "framework/can/can_bus_off_recovery.hpp"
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
  kLinkDown,      // the interface is down (ENETDOWN) or gone (ENODEV, ENXIO): not a bus state;
                  // the backend probes it and reopens it when it is back
};

const char* to_string(CanIoStatus status) noexcept;

struct CanReceived {
  can_frame frame{};
  // Receive time: the kernel's stamp on CLOCK_MONOTONIC (SocketCAN), or the bus's own clock.
  std::int64_t timestamp_ns = 0;
  CanErrorReport error{};         // meaningful when receive() returned kBusError
};

// What a link's user must know beyond the bus state: whether the interface is there at all,
// and whether sends keep being refused (a cut cable at the controller never reaches bus-off:
// the node goes error-passive, the transmit queue fills, every send is refused).
struct CanLinkStatus {
  bool link_up = true;                    // false: interface down or gone (kLinkDown)
  std::uint32_t refused_send_streak = 0;  // sends refused in a row (would-block, bus-off, down)
  std::uint64_t receive_drops = 0;        // frames the kernel dropped for a full receive queue
  bool has_recovery = false;              // the driver runs the bus-off recovery below
  CanRecoveryStatus recovery{};           // (RecoveringCanTransport)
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
  virtual CanLinkStatus link_status() const noexcept { return {}; }
  // The poller's clock, once per tick before it receives: a backend with timed state (the
  // bus-off recovery wait) advances it. Same clock as the receive stamps.
  virtual void on_tick(std::int64_t /*now_ns*/) noexcept {}
  // True when CanReceived::timestamp_ns is on CLOCK_MONOTONIC, the clock the vehicle's tick
  // reads, so a frame's age can include the time it waited in a queue.
  virtual bool timestamps_are_monotonic() const noexcept { return false; }
};

// True when the frame can go on a classic CAN bus: dlc <= 8, id within its 11/29-bit format,
// not an error frame.
bool is_valid_data_frame(const can_frame& frame) noexcept;

}  // namespace hitch::can
