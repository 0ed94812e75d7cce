#include "framework/can/can_socket_calls.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace hitch::can {
namespace {

int syscall_result(int r) noexcept { return r < 0 ? -errno : r; }

bool fill_name(ifreq& request, const char* interface_name) noexcept {
  std::memset(&request, 0, sizeof(request));
  const std::size_t length = ::strnlen(interface_name, IFNAMSIZ);
  if (length == 0 || length >= IFNAMSIZ) return false;
  std::memcpy(request.ifr_name, interface_name, length);
  return true;
}

std::int64_t clock_ns(clockid_t clock) noexcept {
  timespec now{};
  ::clock_gettime(clock, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

}  // namespace

int KernelCanSocketCalls::open_raw_socket() noexcept {
  return syscall_result(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
}

void KernelCanSocketCalls::close(int fd) noexcept {
  if (fd >= 0) ::close(fd);
}

int KernelCanSocketCalls::interface_index(int fd, const char* interface_name) noexcept {
  ifreq request;
  if (!fill_name(request, interface_name)) return -EINVAL;
  if (::ioctl(fd, SIOCGIFINDEX, &request) != 0) return -errno;
  return request.ifr_ifindex;
}

int KernelCanSocketCalls::interface_flags(int fd, const char* interface_name, unsigned& flags) noexcept {
  ifreq request;
  if (!fill_name(request, interface_name)) return -EINVAL;
  if (::ioctl(fd, SIOCGIFFLAGS, &request) != 0) return -errno;
  flags = static_cast<unsigned short>(request.ifr_flags);
  return 0;
}

int KernelCanSocketCalls::set_interface_flags(int fd, const char* interface_name, unsigned flags) noexcept {
  ifreq request;
  if (!fill_name(request, interface_name)) return -EINVAL;
  request.ifr_flags = static_cast<short>(flags);
  return syscall_result(::ioctl(fd, SIOCSIFFLAGS, &request));
}

int KernelCanSocketCalls::set_option(int fd, int level, int name, const void* value, socklen_t size) noexcept {
  return syscall_result(::setsockopt(fd, level, name, value, size));
}

int KernelCanSocketCalls::bind(int fd, int interface_index) noexcept {
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = interface_index;
  return syscall_result(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)));
}

ssize_t KernelCanSocketCalls::send(int fd, const can_frame& frame) noexcept {
  const ssize_t written = ::send(fd, &frame, sizeof(frame), MSG_DONTWAIT | MSG_NOSIGNAL);
  return written < 0 ? -errno : written;
}

ssize_t KernelCanSocketCalls::receive(int fd, can_frame& frame, CanReceiveMeta& meta) noexcept {
  iovec io{&frame, sizeof(frame)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr message{};
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof(control);
  const ssize_t got = ::recvmsg(fd, &message, MSG_DONTWAIT);
  if (got < 0) return -errno;
  meta = CanReceiveMeta{};
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof(stamp));
      meta.kernel_realtime_ns = static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&meta.drop_count, CMSG_DATA(c), sizeof(meta.drop_count));
      meta.has_drop_count = true;
    }
  }
  return got;
}

std::int64_t KernelCanSocketCalls::monotonic_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }
std::int64_t KernelCanSocketCalls::realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }

CanSocketCalls& kernel_can_socket_calls() noexcept {
  static KernelCanSocketCalls calls;
  return calls;
}

}  // namespace hitch::can
