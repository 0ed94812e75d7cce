#include "framework/can/recovering_can_transport.hpp"

namespace hitch::can {

void RecoveringCanTransport::advance_to(std::int64_t now_ns) noexcept {
  if (now_ns > now_ns_) now_ns_ = now_ns;
  // A backend that left bus-off without a restart report (SocketCAN's probe saw the carrier).
  if (recovery_.status().state == CanControllerState::kBusOff && inner_->bus_state() != CanBusState::kBusOff) {
    recovery_.on_restart(now_ns_);
  }
  recovery_.advance(now_ns_);
}

void RecoveringCanTransport::on_tick(std::int64_t now_ns) noexcept {
  inner_->on_tick(now_ns);
  advance_to(now_ns);
}

CanIoStatus RecoveringCanTransport::send(const can_frame& frame) noexcept {
  if (!is_valid_data_frame(frame)) return CanIoStatus::kInvalidFrame;
  advance_to(now_ns_);
  if (!recovery_.may_transmit()) {
    ++(recovery_.status().gave_up ? counts_.refused_given_up : counts_.refused_recovering);
    if (refused_streak_ < UINT32_MAX) ++refused_streak_;
    return CanIoStatus::kBusOff;
  }
  const CanIoStatus status = inner_->send(frame);
  refused_streak_ = 0;
  return status;
}

CanIoStatus RecoveringCanTransport::receive(CanReceived& out) noexcept {
  const CanIoStatus status = inner_->receive(out);
  if (status == CanIoStatus::kBusError) {
    // The report's own stamp is when the controller changed state (a restart's wait counts
    // from it), even when the poll reads it later.
    const std::int64_t at_ns = out.timestamp_ns > 0 ? out.timestamp_ns : now_ns_;
    if (at_ns > now_ns_) now_ns_ = at_ns;
    recovery_.on_report(out.error, at_ns);
    recovery_.advance(now_ns_);
  } else if (status == CanIoStatus::kOk) {
    advance_to(out.timestamp_ns);  // a stamp is on the backend's clock: a lower bound of its now
  }
  return status;
}

CanBusState RecoveringCanTransport::bus_state() const noexcept {
  const CanControllerState state = recovery_.status().state;
  if (state == CanControllerState::kBusOff || state == CanControllerState::kRecovering) return CanBusState::kBusOff;
  return inner_->bus_state();
}

CanLinkStatus RecoveringCanTransport::link_status() const noexcept {
  CanLinkStatus status = inner_->link_status();
  // A refused send here never reached the backend: its streak continues this one's.
  if (refused_streak_ > status.refused_send_streak) status.refused_send_streak = refused_streak_;
  status.has_recovery = true;
  status.recovery = recovery_.status();
  return status;
}

}  // namespace hitch::can
