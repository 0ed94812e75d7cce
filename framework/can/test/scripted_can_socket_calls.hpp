#pragma once
// A kernel for SocketCanTransport's tests: one CAN interface whose presence, flags and
// transmit queue a test scripts, received frames and errors queued in order, and a monotonic
// clock the test moves. It models what the SocketCAN stack does where the transport depends on
// it: frames wait in a txqueuelen-long queue while nothing acknowledges them (ENOBUFS when it is
// full); taking the interface down drops that queue; a bus-off turns the carrier (IFF_RUNNING)
// off until a restart.
#include <linux/can/raw.h>
#include <net/if.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "framework/can/can_socket_calls.hpp"

namespace hitch::can::test {

class ScriptedCanSocketCalls final : public CanSocketCalls {
 public:
  struct Received {
    ssize_t result = sizeof(can_frame);  // or -errno
    can_frame frame{};
    CanReceiveMeta meta{};
  };

  // The interface.
  std::string interface_name = "can0";
  bool present = true;
  int index = 7;
  unsigned flags = IFF_UP | IFF_RUNNING;
  int socket_error = 0;          // -errno for socket()
  int set_flags_error = 0;       // -errno for SIOCSIFFLAGS (e.g. -EPERM)
  bool acknowledged = true;      // false: a no-ACK outage, frames wait in the queue
  std::size_t txqueuelen = 10;
  int send_error = 0;            // -errno every send returns while non-zero (ENETDOWN, ENXIO)
  bool restart_on_up = true;     // bringing the interface up restarts the controller

  // What the transport did.
  std::vector<can_frame> on_the_bus;   // frames acknowledged on the bus, in order
  std::deque<can_frame> tx_queue;
  std::vector<unsigned> flag_writes;
  std::vector<int> bound_indices;
  std::vector<std::pair<int, int>> options;  // (level, name)
  std::vector<can_filter> filters;
  int open_sockets = 0;
  int sockets_opened = 0;

  std::deque<Received> inbox;
  std::int64_t monotonic = 0;
  std::int64_t realtime_minus_monotonic = 1'766'000'000'000'000'000;  // late 2025 on the wall

  void advance_ms(std::int64_t ms) { monotonic += ms * 1'000'000; }

  // The bus acknowledges again: whatever waits in the queue goes out now.
  void restore_acknowledgement() {
    acknowledged = true;
    while (!tx_queue.empty()) {
      on_the_bus.push_back(tx_queue.front());
      tx_queue.pop_front();
    }
  }

  void unplug() {
    present = false;
    flags = 0;
  }
  void replug(int new_index) {
    present = true;
    index = new_index;
    flags = IFF_UP | IFF_RUNNING;
  }

  int open_raw_socket() noexcept override {
    if (socket_error != 0) return socket_error;
    ++open_sockets;
    ++sockets_opened;
    return 100 + sockets_opened;
  }
  void close(int fd) noexcept override {
    if (fd >= 0) --open_sockets;
  }
  int interface_index(int, const char* name) noexcept override {
    return present && interface_name == name ? index : -ENODEV;
  }
  int interface_flags(int, const char* name, unsigned& out) noexcept override {
    if (!present || interface_name != name) return -ENODEV;
    out = flags;
    return 0;
  }
  int set_interface_flags(int, const char* name, unsigned value) noexcept override {
    if (!present || interface_name != name) return -ENODEV;
    if (set_flags_error != 0) return set_flags_error;
    flag_writes.push_back(value);
    if ((value & IFF_UP) == 0) {
      tx_queue.clear();  // dev_deactivate resets the qdisc
      flags = 0;
    } else {
      flags = IFF_UP | (restart_on_up ? IFF_RUNNING : 0);
    }
    return 0;
  }
  int set_option(int, int level, int name, const void* value, socklen_t size) noexcept override {
    options.emplace_back(level, name);
    if (name == CAN_RAW_FILTER && level == SOL_CAN_RAW) {
      filters.resize(size / sizeof(can_filter));
      std::memcpy(filters.data(), value, size);
    }
    return 0;
  }
  int bind(int, int interface_index) noexcept override {
    bound_indices.push_back(interface_index);
    return present && interface_index == index ? 0 : -ENODEV;
  }
  ssize_t send(int, const can_frame& frame) noexcept override {
    if (send_error != 0) return send_error;
    if (!present) return -ENXIO;
    if ((flags & IFF_UP) == 0) return -ENETDOWN;
    if (acknowledged && (flags & IFF_RUNNING) != 0) {
      on_the_bus.push_back(frame);
      return sizeof(frame);
    }
    if (tx_queue.size() >= txqueuelen) return -ENOBUFS;
    tx_queue.push_back(frame);
    return sizeof(frame);
  }
  ssize_t receive(int, can_frame& frame, CanReceiveMeta& meta) noexcept override {
    if (inbox.empty()) return -EAGAIN;
    const Received r = inbox.front();
    inbox.pop_front();
    if (r.result < 0) return r.result;
    frame = r.frame;
    meta = r.meta;
    return r.result;
  }
  std::int64_t monotonic_ns() noexcept override { return monotonic; }
  std::int64_t realtime_ns() noexcept override { return monotonic + realtime_minus_monotonic; }

  bool has_option(int level, int name) const {
    for (const auto& o : options) {
      if (o.first == level && o.second == name) return true;
    }
    return false;
  }
};

}  // namespace hitch::can::test
