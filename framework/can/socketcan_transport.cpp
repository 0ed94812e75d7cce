#include "framework/can/socketcan_transport.hpp"

#include <linux/can/raw.h>
#include <net/if.h>

#include <cerrno>
#include <cstring>

#include "framework/can/can_frame_compat.hpp"

namespace hitch::can {

bool socketcan_available() noexcept {
  CanSocketCalls& calls = kernel_can_socket_calls();
  const int fd = calls.open_raw_socket();
  if (fd < 0) return fd != -EAFNOSUPPORT;
  calls.close(fd);
  return true;
}

const char* to_string(SocketCanLink link) noexcept {
  switch (link) {
    case SocketCanLink::kUp: return "up";
    case SocketCanLink::kDown: return "down";
    case SocketCanLink::kGone: return "gone";
  }
  return "unknown";
}

SocketCanOpenResult SocketCanTransport::open(const SocketCanConfig& config) {
  return open(config, kernel_can_socket_calls());
}

SocketCanOpenResult SocketCanTransport::open(const SocketCanConfig& config, CanSocketCalls& calls) {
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
  if (config.probe_interval_ns <= 0 || config.reopen_interval_ns <= 0 || config.restart_after_ns < 0 ||
      config.max_stamp_age_ns <= 0) {
    result.error = "SocketCAN: probe, reopen and stamp-age intervals must be positive";
    return result;
  }
  std::unique_ptr<SocketCanTransport> transport(new SocketCanTransport(config, calls));
  const char* step = "socket";
  const int error = transport->open_socket(step);
  if (error != 0) {
    const std::string reason = std::strerror(-error);
    if (error == -EAFNOSUPPORT) {
      result.error = "SocketCAN: this kernel has no AF_CAN support (socket: " + reason + ")";
    } else if (std::strcmp(step, "SIOCGIFINDEX") == 0) {
      result.error = "SocketCAN: no interface " + config.interface_name + ": " + reason;
    } else {
      result.error = std::string("SocketCAN: ") + step + " on " + config.interface_name + ": " + reason;
    }
    return result;
  }
  result.transport = std::move(transport);
  return result;
}

SocketCanTransport::SocketCanTransport(const SocketCanConfig& config, CanSocketCalls& calls)
    : config_(config), calls_(&calls) {
  // Match each id exactly, standard frames only, data frames only.
  for (const std::uint32_t id : config_.ids) filters_.push_back(can_filter{id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
}

SocketCanTransport::~SocketCanTransport() { calls_->close(fd_); }

int SocketCanTransport::open_socket(const char*& step) noexcept {
  step = "socket";
  const int fd = calls_->open_raw_socket();
  if (fd < 0) return fd;
  int error = 0;
  auto fail = [&](const char* what, int e) {
    step = what;
    calls_->close(fd);
    return e;
  };
  const int index = calls_->interface_index(fd, config_.interface_name.c_str());
  if (index <= 0) return fail("SIOCGIFINDEX", index < 0 ? index : -ENODEV);
  if (!filters_.empty()) {
    error = calls_->set_option(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters_.data(),
                               static_cast<socklen_t>(filters_.size() * sizeof(can_filter)));
    if (error != 0) return fail("CAN_RAW_FILTER", error);
  }
  if (config_.receive_error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if ((error = calls_->set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask))) != 0) {
      return fail("CAN_RAW_ERR_FILTER", error);
    }
  }
  const int on = 1;
  if ((error = calls_->set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on))) != 0) {
    return fail("SO_TIMESTAMPNS", error);
  }
  if ((error = calls_->set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on))) != 0) {
    return fail("SO_RXQ_OVFL", error);
  }
  if ((error = calls_->bind(fd, index)) != 0) return fail("bind", error);
  fd_ = fd;
  link_ = SocketCanLink::kUp;
  bus_state_ = CanBusState::kErrorActive;
  last_drop_count_ = 0;
  return 0;
}

CanLinkStatus SocketCanTransport::link_status() const noexcept {
  return CanLinkStatus{link_ == SocketCanLink::kUp, refused_streak_, counts_.receive_drops};
}

void SocketCanTransport::on_link_down(std::int64_t now_ns) noexcept {
  if (link_ != SocketCanLink::kUp) return;
  link_ = SocketCanLink::kDown;
  ++counts_.link_down_events;
  next_probe_ns_ = now_ns;  // a quick down/up is back by the next call
}

void SocketCanTransport::on_link_lost(std::int64_t now_ns) noexcept {
  calls_->close(fd_);
  fd_ = -1;
  link_ = SocketCanLink::kGone;
  ++counts_.link_lost_events;
  has_pending_frame_ = false;
  next_reopen_ns_ = now_ns + config_.reopen_interval_ns;
}

void SocketCanTransport::take_down_and_up(std::int64_t now_ns, std::uint64_t& counter) noexcept {
  unsigned flags = 0;
  int error = calls_->interface_flags(fd_, config_.interface_name.c_str(), flags);
  if (error == 0) error = calls_->set_interface_flags(fd_, config_.interface_name.c_str(), flags & ~unsigned{IFF_UP});
  if (error == 0) error = calls_->set_interface_flags(fd_, config_.interface_name.c_str(), flags | IFF_UP);
  if (error != 0) {
    last_errno_ = -error;
    ++counts_.interface_control_failures;
    return;
  }
  ++counter;
  // The socket sees its own down as ENETDOWN on the next call; the probe then finds it up.
  next_probe_ns_ = now_ns;
  bus_off_since_ns_ = now_ns;
}

void SocketCanTransport::probe(std::int64_t now_ns) noexcept {
  next_probe_ns_ = now_ns + config_.probe_interval_ns;
  ++counts_.probes;
  unsigned flags = 0;
  const int error = calls_->interface_flags(fd_, config_.interface_name.c_str(), flags);
  if (error == -ENODEV || error == -ENXIO) {
    on_link_lost(now_ns);
    return;
  }
  if (error != 0) {
    last_errno_ = -error;
    return;
  }
  const bool up = (flags & IFF_UP) != 0;
  const bool running = (flags & IFF_RUNNING) != 0;
  if (!up) {
    on_link_down(now_ns);
    next_probe_ns_ = now_ns + config_.probe_interval_ns;
    return;
  }
  if (running) {
    if (link_ == SocketCanLink::kDown || bus_state_ == CanBusState::kBusOff) ++counts_.recoveries_seen_by_probe;
    link_ = SocketCanLink::kUp;
    if (bus_state_ == CanBusState::kBusOff) bus_state_ = CanBusState::kErrorActive;
    return;
  }
  // Up without carrier: the controller is bus-off and nothing restarts it (restart-ms 0).
  if (bus_state_ == CanBusState::kBusOff && config_.restart_after_ns > 0 &&
      now_ns - bus_off_since_ns_ >= config_.restart_after_ns) {
    take_down_and_up(now_ns, counts_.restarts);
  }
}

bool SocketCanTransport::service(std::int64_t now_ns) noexcept {
  if (link_ == SocketCanLink::kGone) {
    if (now_ns < next_reopen_ns_) return false;
    const char* step = nullptr;
    const int error = open_socket(step);
    if (error != 0) {
      last_errno_ = -error;
      ++counts_.reopen_failures;
      next_reopen_ns_ = now_ns + config_.reopen_interval_ns;
      return false;
    }
    ++counts_.reopens;
    probe(now_ns);  // bound to the new interface: is it up and running?
  } else if ((link_ == SocketCanLink::kDown || bus_state_ == CanBusState::kBusOff) && now_ns >= next_probe_ns_) {
    probe(now_ns);
  }
  return link_ == SocketCanLink::kUp && bus_state_ != CanBusState::kBusOff;
}

CanIoStatus SocketCanTransport::refuse(CanIoStatus status) noexcept {
  ++counts_.refused_sends;
  if (refused_streak_ < UINT32_MAX) ++refused_streak_;
  return status;
}

CanIoStatus SocketCanTransport::send(const can_frame& frame) noexcept {
  if (!is_valid_data_frame(frame)) return CanIoStatus::kInvalidFrame;
  const std::int64_t now = calls_->monotonic_ns();
  if (!service(now)) return refuse(link_ == SocketCanLink::kUp ? CanIoStatus::kBusOff : CanIoStatus::kLinkDown);
  const ssize_t written = calls_->send(fd_, frame);
  if (written == static_cast<ssize_t>(sizeof(frame))) {
    ++counts_.sent;
    refused_streak_ = 0;
    kernel_refusal_streak_ = 0;
    return CanIoStatus::kOk;
  }
  const int error = written < 0 ? static_cast<int>(-written) : EPROTO;
  last_errno_ = error;
  if (error == EAGAIN || error == ENOBUFS) {
    ++counts_.kernel_refusals;
    if (++kernel_refusal_streak_ == config_.flush_after_refused_sends && config_.flush_after_refused_sends > 0) {
      kernel_refusal_streak_ = 0;
      take_down_and_up(now, counts_.flushes);
    }
    return refuse(CanIoStatus::kWouldBlock);
  }
  if (error == ENETDOWN) {
    on_link_down(now);
    return refuse(CanIoStatus::kLinkDown);
  }
  if (error == ENODEV || error == ENXIO) {
    on_link_lost(now);
    return refuse(CanIoStatus::kLinkDown);
  }
  return refuse(CanIoStatus::kIoError);
}

std::int64_t SocketCanTransport::monotonic_stamp(const CanReceiveMeta& meta) noexcept {
  const std::int64_t read_mono = calls_->monotonic_ns();
  if (meta.kernel_realtime_ns == 0) {
    ++counts_.stamp_fallbacks;
    return read_mono;
  }
  const std::int64_t offset = calls_->realtime_ns() - read_mono;
  const std::int64_t stamp = meta.kernel_realtime_ns - offset;
  if (stamp > read_mono || read_mono - stamp > config_.max_stamp_age_ns) {
    ++counts_.stamp_fallbacks;  // the realtime clock stepped between the stamp and the read
    return read_mono;
  }
  return stamp;
}

CanIoStatus SocketCanTransport::receive(CanReceived& out) noexcept {
  const std::int64_t now = calls_->monotonic_ns();
  if (has_pending_frame_) {
    has_pending_frame_ = false;
    out = pending_;
    return classify(out, now);
  }
  service(now);
  if (link_ == SocketCanLink::kGone) return CanIoStatus::kLinkDown;
  CanReceiveMeta meta;
  const ssize_t got = calls_->receive(fd_, out.frame, meta);
  if (got < 0) {
    const int error = static_cast<int>(-got);
    last_errno_ = error;
    if (error == EAGAIN || error == EWOULDBLOCK) return CanIoStatus::kWouldBlock;
    if (error == ENETDOWN) {
      on_link_down(now);
      return CanIoStatus::kLinkDown;
    }
    if (error == ENODEV || error == ENXIO) {
      on_link_lost(now);
      return CanIoStatus::kLinkDown;
    }
    return CanIoStatus::kIoError;
  }
  if (got != static_cast<ssize_t>(sizeof(can_frame))) {
    // A CAN FD frame cannot arrive on a socket without CAN_RAW_FD_FRAMES; anything else is
    // a kernel contract violation, reported rather than half-read.
    last_errno_ = EPROTO;
    return CanIoStatus::kIoError;
  }
  out.timestamp_ns = monotonic_stamp(meta);
  if (meta.has_drop_count && meta.drop_count != last_drop_count_) {
    // Cumulative and wrapping: the difference is what the queue lost since the last frame.
    // The loss is reported first, as the rx-overflow error frame every hitch bus gives; the
    // frame that carried the count follows on the next call.
    const std::uint32_t lost = meta.drop_count - last_drop_count_;
    last_drop_count_ = meta.drop_count;
    counts_.receive_drops += lost;
    ++counts_.overflow_reports;
    pending_ = out;
    has_pending_frame_ = true;
    out.frame = make_rx_overflow_error_frame();
    out.error = decode_error_frame(out.frame);
    return CanIoStatus::kBusError;
  }
  return classify(out, now);
}

CanIoStatus SocketCanTransport::classify(CanReceived& out, std::int64_t now_ns) noexcept {
  if (!is_error_frame(out.frame)) return CanIoStatus::kOk;
  out.error = decode_error_frame(out.frame);
  const CanBusState before = bus_state_;
  bus_state_ = next_bus_state(bus_state_, out.error);
  if (bus_state_ == CanBusState::kBusOff && before != CanBusState::kBusOff) {
    bus_off_since_ns_ = now_ns;
    next_probe_ns_ = now_ns + config_.probe_interval_ns;
  }
  return CanIoStatus::kBusError;
}

}  // namespace hitch::can
