#pragma once
// The vehicle backend: a raw SocketCAN socket on a named interface (can0, vcan0), with kernel
// filters for the ids in use, error frames enabled and decoded, non-blocking I/O and kernel
// receive timestamps (SO_TIMESTAMPNS, CLOCK_REALTIME as the kernel stamps it).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/can/can_transport.hpp"

namespace hitch::can {

struct SocketCanConfig {
  std::string interface_name;        // e.g. "can0"
  std::vector<std::uint32_t> ids;    // 11-bit ids to receive; empty receives every id
  bool receive_error_frames = true;  // CAN_RAW_ERR_FILTER = CAN_ERR_MASK
};

struct SocketCanOpenResult {
  std::unique_ptr<class SocketCanTransport> transport;  // null on failure
  std::string error;                                    // why, when transport is null
};

// False where the kernel has no AF_CAN (socket() fails with EAFNOSUPPORT).
bool socketcan_available() noexcept;

class SocketCanTransport final : public CanTransport {
 public:
  static SocketCanOpenResult open(const SocketCanConfig& config);
  ~SocketCanTransport() override;

  CanIoStatus send(const can_frame& frame) noexcept override;
  CanIoStatus receive(CanReceived& out) noexcept override;
  CanBusState bus_state() const noexcept override { return bus_state_; }

  int fd() const noexcept { return fd_; }          // for poll() by the runtime
  int last_errno() const noexcept { return last_errno_; }

 private:
  explicit SocketCanTransport(int fd) noexcept : fd_(fd) {}
  int fd_;
  int last_errno_ = 0;
  CanBusState bus_state_ = CanBusState::kErrorActive;
};

}  // namespace hitch::can
