#pragma once
// The vehicle backend: a raw SocketCAN socket on a named interface (can0, vcan0), with kernel
// filters for the ids the node receives, error frames enabled and decoded, receive-queue drops
// reported (SO_RXQ_OVFL), non-blocking I/O and receive timestamps on CLOCK_MONOTONIC.
//
// It survives what a vehicle's bus does to it (docs/can.md, "SocketCAN on the vehicle"):
// - bus-off without a restart frame (restart-ms 0, `ip link set can0 down/up`): while bus-off
//   or down, sends are refused locally and the interface's flags are probed every
//   probe_interval_ns; IFF_UP and IFF_RUNNING together mean the controller is back (the kernel
//   turns the carrier off at bus-off and on at restart). Bus-off lasting restart_after_ns is
//   restarted here by taking the interface down and up (needs CAP_NET_ADMIN).
// - ENETDOWN is the link down, not bus-off; ENODEV / ENXIO (a USB adapter unplugged) close the
//   socket, which is reopened by name every reopen_interval_ns until the interface is back.
// - a streak of flush_after_refused_sends refused sends (ENOBUFS: a no-ACK outage fills the
//   transmit queue) flushes the queue by a down/up, so commands queued during the outage do
//   not go out as fresh ones when the bus returns.
// The kernel stamps frames on CLOCK_REALTIME only (SO_TIMESTAMPNS and SO_TIMESTAMPING alike);
// each stamp is moved onto CLOCK_MONOTONIC by the realtime - monotonic offset read right after
// recvmsg, and a stamp that a clock step would put in the future or more than
// max_stamp_age_ns back is replaced by the read time (counted).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/can/can_socket_calls.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::can {

struct SocketCanConfig {
  std::string interface_name;        // e.g. "can0"
  std::vector<std::uint32_t> ids;    // 11-bit ids to receive; empty receives every id
  bool receive_error_frames = true;  // CAN_RAW_ERR_FILTER = CAN_ERR_MASK
  std::int64_t probe_interval_ns = 50'000'000;
  std::int64_t reopen_interval_ns = 500'000'000;
  std::int64_t restart_after_ns = 1'000'000'000;  // 0: never restart a bus-off here
  std::uint32_t flush_after_refused_sends = 16;   // 0: never flush
  std::int64_t max_stamp_age_ns = 1'000'000'000;
};

struct SocketCanOpenResult {
  std::unique_ptr<class SocketCanTransport> transport;  // null on failure
  std::string error;                                    // why, when transport is null
};

// False where the kernel has no AF_CAN (socket() fails with EAFNOSUPPORT).
bool socketcan_available() noexcept;

enum class SocketCanLink : std::uint8_t { kUp, kDown, kGone };
const char* to_string(SocketCanLink link) noexcept;

struct SocketCanCounts {
  std::uint64_t sent = 0;
  std::uint64_t refused_sends = 0;       // every refused send (would-block, bus-off, down)
  std::uint64_t kernel_refusals = 0;     // ENOBUFS / EAGAIN from the kernel
  std::uint64_t receive_drops = 0;       // SO_RXQ_OVFL: frames lost to a full receive queue
  std::uint64_t overflow_reports = 0;    // rx-overflow reports handed to the caller
  std::uint64_t link_down_events = 0;    // ENETDOWN, or the probe found IFF_UP clear
  std::uint64_t link_lost_events = 0;    // ENODEV / ENXIO: socket closed
  std::uint64_t reopens = 0;             // socket reopened after the interface came back
  std::uint64_t reopen_failures = 0;
  std::uint64_t probes = 0;
  std::uint64_t recoveries_seen_by_probe = 0;  // bus-off or down ended without a restart frame
  std::uint64_t restarts = 0;            // down/up after a long bus-off
  std::uint64_t flushes = 0;             // down/up after a refused-send streak
  std::uint64_t interface_control_failures = 0;  // a down/up refused (EPERM without CAP_NET_ADMIN)
  std::uint64_t stamp_fallbacks = 0;     // receive stamps replaced by the read time
};

class SocketCanTransport final : public CanTransport {
 public:
  static SocketCanOpenResult open(const SocketCanConfig& config);
  // Against scripted kernel behaviour; calls must outlive the transport.
  static SocketCanOpenResult open(const SocketCanConfig& config, CanSocketCalls& calls);
  ~SocketCanTransport() override;

  CanIoStatus send(const can_frame& frame) noexcept override;
  CanIoStatus receive(CanReceived& out) noexcept override;
  CanBusState bus_state() const noexcept override { return bus_state_; }
  CanLinkStatus link_status() const noexcept override;
  bool timestamps_are_monotonic() const noexcept override { return true; }

  int fd() const noexcept { return fd_; }  // for poll(); -1 while the interface is gone
  int last_errno() const noexcept { return last_errno_; }
  SocketCanLink link() const noexcept { return link_; }
  const SocketCanCounts& counts() const noexcept { return counts_; }

 private:
  SocketCanTransport(const SocketCanConfig& config, CanSocketCalls& calls);
  // Opens, configures and binds a socket; 0 or -errno, `step` names the failing call.
  int open_socket(const char*& step) noexcept;
  // Runs the probes and reopens that are due; false while sends must be refused.
  bool service(std::int64_t now_ns) noexcept;
  void probe(std::int64_t now_ns) noexcept;
  void take_down_and_up(std::int64_t now_ns, std::uint64_t& counter) noexcept;
  void on_link_down(std::int64_t now_ns) noexcept;
  void on_link_lost(std::int64_t now_ns) noexcept;
  CanIoStatus refuse(CanIoStatus status) noexcept;
  CanIoStatus classify(CanReceived& out, std::int64_t now_ns) noexcept;  // data or error frame
  std::int64_t monotonic_stamp(const CanReceiveMeta& meta) noexcept;

  SocketCanConfig config_;
  CanSocketCalls* calls_;
  std::vector<can_filter> filters_;
  int fd_ = -1;
  int last_errno_ = 0;
  CanBusState bus_state_ = CanBusState::kErrorActive;
  SocketCanLink link_ = SocketCanLink::kUp;
  std::int64_t next_probe_ns_ = 0;
  std::int64_t next_reopen_ns_ = 0;
  std::int64_t bus_off_since_ns_ = 0;
  std::uint32_t refused_streak_ = 0;
  std::uint32_t kernel_refusal_streak_ = 0;
  std::uint32_t last_drop_count_ = 0;
  bool has_pending_frame_ = false;
  CanReceived pending_{};
  SocketCanCounts counts_{};
};

}  // namespace hitch::can
