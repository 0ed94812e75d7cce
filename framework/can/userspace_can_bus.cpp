#include "framework/can/userspace_can_bus.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hitch::can {

namespace {

bool fill_address(const std::string& path, sockaddr_un& address) {
  if (path.empty() || path.size() >= sizeof(address.sun_path)) return false;
  address = sockaddr_un{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return true;
}

std::string errno_text(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

CanBrokerOpenResult CanBroker::open(const CanBrokerConfig& config) {
  CanBrokerOpenResult result;
  sockaddr_un address{};
  if (!fill_address(config.socket_path, address)) {
    result.error = "CAN broker: socket path '" + config.socket_path + "' is empty or too long";
    return result;
  }
  if (config.max_clients == 0 || config.max_clients > 64) {
    result.error = "CAN broker: max_clients must be between 1 and 64";
    return result;
  }
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    result.error = errno_text("CAN broker: socket");
    return result;
  }
  ::unlink(config.socket_path.c_str());  // a stale socket file from a previous run
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      ::listen(fd, static_cast<int>(config.max_clients)) != 0) {
    result.error = errno_text("CAN broker: bind/listen on " + config.socket_path);
    ::close(fd);
    return result;
  }
  result.broker.reset(new CanBroker(config, fd));
  return result;
}

CanBroker::CanBroker(const CanBrokerConfig& config, int listen_fd)
    : socket_path_(config.socket_path), listen_fd_(listen_fd), clients_(config.max_clients),
      delayed_(config.delay_capacity), faults_(config.seed), bus_off_config_(config.bus_off) {}

CanBroker::~CanBroker() {
  for (std::size_t i = 0; i < clients_.size(); ++i) close_client(i);
  ::close(listen_fd_);
  ::unlink(socket_path_.c_str());
}

std::size_t CanBroker::connected_clients() const noexcept {
  std::size_t count = 0;
  for (const Client& client : clients_) count += client.fd >= 0 ? 1 : 0;
  return count;
}

bool CanBroker::has_client(std::string_view node_name) const noexcept {
  for (const Client& client : clients_) {
    if (client.fd >= 0 && client.named && node_name == client.name) return true;
  }
  return false;
}

void CanBroker::wait(int timeout_ms) noexcept {
  // Fixed-size poll set: the listening socket plus every client slot (-1 slots are ignored).
  pollfd fds[65];
  const std::size_t count = clients_.size() < 64 ? clients_.size() : 64;
  fds[0] = pollfd{listen_fd_, POLLIN, 0};
  for (std::size_t i = 0; i < count; ++i) fds[i + 1] = pollfd{clients_[i].fd, POLLIN, 0};
  ::poll(fds, static_cast<nfds_t>(count + 1), timeout_ms);
}

void CanBroker::close_client(std::size_t index) noexcept {
  Client& client = clients_[index];
  if (client.fd >= 0) ::close(client.fd);
  client = Client{};
}

bool CanBroker::is_bus_off(Client& client, std::int64_t now_ns) noexcept {
  client.controller.advance(now_ns);
  return !client.controller.on_bus();
}

void CanBroker::accept_clients() noexcept {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    bool placed = false;
    for (Client& client : clients_) {
      if (client.fd < 0) {
        client = Client{};
        client.fd = fd;
        client.controller = EmulatedBusOff(bus_off_config_);
        placed = true;
        break;
      }
    }
    if (!placed) {
      ++counts_.rejected_clients;
      ::close(fd);
    }
  }
}

void CanBroker::send_to(std::size_t index, const can_frame& frame, std::int64_t now_ns) noexcept {
  Client& client = clients_[index];
  CanWirePacket packet;
  packet.kind = CanWirePacket::kFrame;
  packet.timestamp_ns = now_ns;
  packet.frame = frame;
  const ssize_t sent = ::send(client.fd, &packet, sizeof(packet), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (sent == static_cast<ssize_t>(sizeof(packet))) return;
  if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    // The node is not reading fast enough: like a controller's rx overflow, it is told.
    ++counts_.client_overflows;
    client.overflow_report_pending = true;
    return;
  }
  close_client(index);
}

void CanBroker::forward(std::size_t sender, const can_frame& frame, std::int64_t now_ns) noexcept {
  can_frame on_wire = frame;
  const CanFaultDecision fate = faults_.apply(on_wire);
  ++counts_.forwarded;
  if (fate.drop) return;
  if (fate.delay_ns > 0) {
    for (Delayed& slot : delayed_) {
      if (!slot.used) {
        slot = Delayed{on_wire, sender, now_ns + fate.delay_ns, sequence_++, true};
        return;
      }
    }
    ++counts_.delay_buffer_full;
  }
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    if (i == sender || clients_[i].fd < 0 || !clients_[i].named || is_bus_off(clients_[i], now_ns)) continue;
    send_to(i, on_wire, now_ns);
  }
}

void CanBroker::read_client(std::size_t index, std::int64_t now_ns) noexcept {
  for (;;) {
    Client& client = clients_[index];
    if (client.fd < 0) return;
    CanWirePacket packet;
    const ssize_t got = ::recv(client.fd, &packet, sizeof(packet), MSG_DONTWAIT);
    if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (got <= 0) {
      close_client(index);
      return;
    }
    const bool well_formed = got == static_cast<ssize_t>(sizeof(packet)) &&
                             (packet.kind == CanWirePacket::kHello ? !client.named
                                                                   : packet.kind == CanWirePacket::kFrame && client.named &&
                                                                         is_valid_data_frame(packet.frame));
    if (!well_formed) {
      ++counts_.malformed_packets;
      close_client(index);
      return;
    }
    if (packet.kind == CanWirePacket::kHello) {
      std::memcpy(client.name, packet.node_name, sizeof(client.name));
      client.name[sizeof(client.name) - 1] = '\0';
      client.named = true;
      continue;
    }
    if (is_bus_off(client, now_ns)) {
      ++counts_.refused_bus_off;
      continue;
    }
    forward(index, packet.frame, now_ns);
  }
}

void CanBroker::send_error_reports(std::int64_t now_ns) noexcept {
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    Client& client = clients_[i];
    if (client.fd < 0) continue;
    client.controller.advance(now_ns);
    can_frame report{};
    std::int64_t at_ns = 0;
    while (client.fd >= 0 && client.controller.pop_report(report, at_ns)) send_to(i, report, at_ns);
    if (client.fd >= 0 && client.overflow_report_pending) {
      client.overflow_report_pending = false;
      send_to(i, make_rx_overflow_error_frame(), now_ns);
    }
  }
}

void CanBroker::release_delayed(std::int64_t now_ns) noexcept {
  for (;;) {
    Delayed* earliest = nullptr;
    for (Delayed& slot : delayed_) {
      if (!slot.used || slot.release_at_ns > now_ns) continue;
      if (earliest == nullptr || slot.release_at_ns < earliest->release_at_ns ||
          (slot.release_at_ns == earliest->release_at_ns && slot.sequence < earliest->sequence)) {
        earliest = &slot;
      }
    }
    if (earliest == nullptr) return;
    earliest->used = false;
    for (std::size_t i = 0; i < clients_.size(); ++i) {
      if (i == earliest->sender || clients_[i].fd < 0 || !clients_[i].named || is_bus_off(clients_[i], now_ns)) continue;
      send_to(i, earliest->frame, now_ns);
    }
  }
}

void CanBroker::service(std::int64_t now_ns) noexcept {
  accept_clients();
  send_error_reports(now_ns);
  release_delayed(now_ns);
  for (std::size_t i = 0; i < clients_.size(); ++i) read_client(i, now_ns);
  send_error_reports(now_ns);
}

bool CanBroker::inject_bus_off(std::string_view node_name, std::int64_t now_ns, std::int64_t duration_ns) noexcept {
  if (duration_ns < 0) return false;
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    Client& client = clients_[i];
    if (client.fd < 0 || !client.named || node_name != client.name) continue;
    client.controller.disturb(now_ns, duration_ns);
    send_error_reports(now_ns);
    return true;
  }
  return false;
}

UserspaceCanOpenResult UserspaceCanClient::connect(const std::string& socket_path, std::string_view node_name) {
  UserspaceCanOpenResult result;
  sockaddr_un address{};
  if (!fill_address(socket_path, address)) {
    result.error = "CAN client: socket path '" + socket_path + "' is empty or too long";
    return result;
  }
  if (node_name.empty() || node_name.size() >= sizeof(CanWirePacket::node_name)) {
    result.error = "CAN client: node name must have 1 to 31 characters";
    return result;
  }
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    result.error = errno_text("CAN client: socket");
    return result;
  }
  std::unique_ptr<UserspaceCanClient> client(new UserspaceCanClient(fd));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    result.error = errno_text("CAN client: connect to " + socket_path);
    return result;
  }
  CanWirePacket hello;
  hello.kind = CanWirePacket::kHello;
  std::memcpy(hello.node_name, node_name.data(), node_name.size());
  if (::send(fd, &hello, sizeof(hello), MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof(hello))) {
    result.error = errno_text("CAN client: hello to " + socket_path);
    return result;
  }
  result.client = std::move(client);
  return result;
}

UserspaceCanClient::~UserspaceCanClient() { ::close(fd_); }

CanIoStatus UserspaceCanClient::send(const can_frame& frame) noexcept {
  if (!is_valid_data_frame(frame)) return CanIoStatus::kInvalidFrame;
  if (state_ == CanBusState::kBusOff) return CanIoStatus::kBusOff;
  CanWirePacket packet;
  packet.frame = frame;
  const ssize_t sent = ::send(fd_, &packet, sizeof(packet), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (sent == static_cast<ssize_t>(sizeof(packet))) return CanIoStatus::kOk;
  last_errno_ = errno;
  if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) return CanIoStatus::kWouldBlock;
  if (sent < 0 && (errno == EPIPE || errno == ECONNRESET)) return CanIoStatus::kClosed;
  return CanIoStatus::kIoError;
}

CanIoStatus UserspaceCanClient::receive(CanReceived& out) noexcept {
  CanWirePacket packet;
  const ssize_t got = ::recv(fd_, &packet, sizeof(packet), MSG_DONTWAIT);
  if (got < 0) {
    last_errno_ = errno;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return CanIoStatus::kWouldBlock;
    return errno == ECONNRESET ? CanIoStatus::kClosed : CanIoStatus::kIoError;
  }
  if (got == 0) return CanIoStatus::kClosed;
  if (got != static_cast<ssize_t>(sizeof(packet)) || packet.kind != CanWirePacket::kFrame) {
    last_errno_ = EPROTO;
    return CanIoStatus::kIoError;
  }
  out.frame = packet.frame;
  out.timestamp_ns = packet.timestamp_ns;
  if (is_error_frame(out.frame)) {
    out.error = decode_error_frame(out.frame);
    state_ = next_bus_state(state_, out.error);
    return CanIoStatus::kBusError;
  }
  return CanIoStatus::kOk;
}

bool UserspaceCanClient::wait_readable(int timeout_ms) noexcept {
  pollfd fd{fd_, POLLIN, 0};
  return ::poll(&fd, 1, timeout_ms) > 0 && (fd.revents & POLLIN) != 0;
}

}  // namespace hitch::can
