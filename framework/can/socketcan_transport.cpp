#include "framework/can/socketcan_transport.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace hitch::can {

bool socketcan_available() noexcept {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return errno != EAFNOSUPPORT;
  ::close(fd);
  return true;
}

namespace {
std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }
}  // namespace

SocketCanOpenResult SocketCanTransport::open(const SocketCanConfig& config) {
  SocketCanOpenResult result;
  if (config.interface_name.empty() || config.interface_name.size() >= IFNAMSIZ) {
    result.error = "SocketCAN: interface name '" + config.interface_name + "' is empty or too long";
    return result;
  }
  for (const std::uint32_t id : config.ids) {
    if (id > CAN_SFF_MASK) {
      result.error = "SocketCAN: filter id " + std::to_string(id) + " is not an 11-bit id";
      return result;
    }
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    result.error = errno == EAFNOSUPPORT ? "SocketCAN: this kernel has no AF_CAN support (socket: " +
                                               std::string(std::strerror(errno)) + ")"
                                         : errno_text("SocketCAN: socket");
    return result;
  }
  std::unique_ptr<SocketCanTransport> transport(new SocketCanTransport(fd));
  const unsigned index = ::if_nametoindex(config.interface_name.c_str());
  if (index == 0) {
    result.error = errno_text(("SocketCAN: no interface " + config.interface_name).c_str());
    return result;
  }
  if (!config.ids.empty()) {
    std::vector<can_filter> filters;
    for (const std::uint32_t id : config.ids) {
      // Match the id exactly, standard frames only, data frames only.
      filters.push_back(can_filter{id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      result.error = errno_text("SocketCAN: CAN_RAW_FILTER");
      return result;
    }
  }
  if (config.receive_error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
      result.error = errno_text("SocketCAN: CAN_RAW_ERR_FILTER");
      return result;
    }
  }
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) {
    result.error = errno_text("SocketCAN: SO_TIMESTAMPNS");
    return result;
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    result.error = errno_text(("SocketCAN: bind to " + config.interface_name).c_str());
    return result;
  }
  result.transport = std::move(transport);
  return result;
}

SocketCanTransport::~SocketCanTransport() { ::close(fd_); }

CanIoStatus SocketCanTransport::send(const can_frame& frame) noexcept {
  if (!is_valid_data_frame(frame)) return CanIoStatus::kInvalidFrame;
  if (bus_state_ == CanBusState::kBusOff) return CanIoStatus::kBusOff;
  const ssize_t written = ::send(fd_, &frame, sizeof(frame), MSG_DONTWAIT);
  if (written == static_cast<ssize_t>(sizeof(frame))) return CanIoStatus::kOk;
  last_errno_ = errno;
  if (written < 0 && (errno == EAGAIN || errno == ENOBUFS)) return CanIoStatus::kWouldBlock;
  if (written < 0 && errno == ENETDOWN) return CanIoStatus::kBusOff;
  return CanIoStatus::kIoError;
}

CanIoStatus SocketCanTransport::receive(CanReceived& out) noexcept {
  iovec io{&out.frame, sizeof(out.frame)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr message{};
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof(control);
  const ssize_t got = ::recvmsg(fd_, &message, MSG_DONTWAIT);
  if (got < 0) {
    last_errno_ = errno;
    return (errno == EAGAIN || errno == EWOULDBLOCK) ? CanIoStatus::kWouldBlock : CanIoStatus::kIoError;
  }
  if (got != static_cast<ssize_t>(sizeof(can_frame))) {
    // A CAN FD frame cannot arrive on a socket without CAN_RAW_FD_FRAMES; anything else is
    // a kernel contract violation, reported rather than half-read.
    last_errno_ = EPROTO;
    return CanIoStatus::kIoError;
  }
  out.timestamp_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof(stamp));
      out.timestamp_ns = static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
    }
  }
  if (is_error_frame(out.frame)) {
    out.error = decode_error_frame(out.frame);
    bus_state_ = next_bus_state(bus_state_, out.error);
    return CanIoStatus::kBusError;
  }
  return CanIoStatus::kOk;
}

}  // namespace hitch::can
