#pragma once
// The system calls a SocketCAN transport makes, behind one small interface, so the transport's
// state logic (bus-off recovery, link loss and reopen, refused-send streaks, receive overflow,
// timestamps) can be tested against scripted kernel behaviour. KernelCanSocketCalls is the
// real thing: each member is one call, errors come back as -errno (never through errno, so a
// script needs no global state). Nothing here allocates.
#include <linux/can.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <cstdint>

namespace hitch::can {

// What recvmsg's control messages said about one received frame.
struct CanReceiveMeta {
  std::int64_t kernel_realtime_ns = 0;  // SO_TIMESTAMPNS (CLOCK_REALTIME); 0 when absent
  bool has_drop_count = false;          // SO_RXQ_OVFL control message present
  std::uint32_t drop_count = 0;         // the socket's cumulative receive-queue drops
};

class CanSocketCalls {
 public:
  virtual ~CanSocketCalls() = default;

  virtual int open_raw_socket() noexcept = 0;  // non-blocking, close-on-exec; fd or -errno
  virtual void close(int fd) noexcept = 0;
  // SIOCGIFINDEX: the interface's index (> 0) or -errno (-ENODEV when there is none).
  virtual int interface_index(int fd, const char* interface_name) noexcept = 0;
  // SIOCGIFFLAGS / SIOCSIFFLAGS (IFF_UP, IFF_RUNNING): 0 or -errno.
  virtual int interface_flags(int fd, const char* interface_name, unsigned& flags) noexcept = 0;
  virtual int set_interface_flags(int fd, const char* interface_name, unsigned flags) noexcept = 0;
  virtual int set_option(int fd, int level, int name, const void* value, socklen_t size) noexcept = 0;
  virtual int bind(int fd, int interface_index) noexcept = 0;
  // send / recvmsg with MSG_DONTWAIT: bytes or -errno.
  virtual ssize_t send(int fd, const can_frame& frame) noexcept = 0;
  virtual ssize_t receive(int fd, can_frame& frame, CanReceiveMeta& meta) noexcept = 0;
  virtual std::int64_t monotonic_ns() noexcept = 0;
  virtual std::int64_t realtime_ns() noexcept = 0;
};

class KernelCanSocketCalls final : public CanSocketCalls {
 public:
  int open_raw_socket() noexcept override;
  void close(int fd) noexcept override;
  int interface_index(int fd, const char* interface_name) noexcept override;
  int interface_flags(int fd, const char* interface_name, unsigned& flags) noexcept override;
  int set_interface_flags(int fd, const char* interface_name, unsigned flags) noexcept override;
  int set_option(int fd, int level, int name, const void* value, socklen_t size) noexcept override;
  int bind(int fd, int interface_index) noexcept override;
  ssize_t send(int fd, const can_frame& frame) noexcept override;
  ssize_t receive(int fd, can_frame& frame, CanReceiveMeta& meta) noexcept override;
  std::int64_t monotonic_ns() noexcept override;
  std::int64_t realtime_ns() noexcept override;
};

// The process's kernel calls (stateless, shared by every transport that does not get a script).
CanSocketCalls& kernel_can_socket_calls() noexcept;

}  // namespace hitch::can
