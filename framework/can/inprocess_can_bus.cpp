#include "framework/can/inprocess_can_bus.hpp"

namespace hitch::can {

InProcessCanBus::InProcessCanBus(const InProcessCanBusConfig& config) : faults_(config.seed) {
  endpoints_.reserve(config.endpoints);
  for (std::size_t i = 0; i < config.endpoints; ++i) endpoints_.emplace_back(*this, i, config.queue_capacity);
}

bool InProcessCanBus::inject_bus_off(std::size_t index, std::int64_t duration_ns) noexcept {
  if (index >= endpoints_.size() || duration_ns < 0) return false;
  Endpoint& node = endpoints_[index];
  node.bus_off_report_pending_ = true;
  node.restart_pending_ = true;
  node.bus_off_until_ns_ = now_ns_ + duration_ns;
  return true;
}

void InProcessCanBus::broadcast(std::size_t sender, const can_frame& frame) noexcept {
  can_frame on_wire = frame;
  const CanFaultDecision fate = faults_.apply(on_wire);
  ++counts_.frames_sent;
  if (fate.drop) return;
  const std::uint64_t sequence = sequence_++;
  for (Endpoint& node : endpoints_) {
    if (node.index_ == sender) continue;
    // A bus-off controller takes no part in the bus: it neither sends nor receives.
    if (node.restart_pending_ && now_ns_ < node.bus_off_until_ns_) continue;
    if (!node.enqueue(on_wire, now_ns_ + fate.delay_ns, sequence)) {
      ++counts_.rx_overflows;
      node.overflow_report_pending_ = true;
    }
  }
}

InProcessCanBus::Endpoint::Endpoint(InProcessCanBus& bus, std::size_t index, std::size_t capacity)
    : bus_(&bus), index_(index), slots_(capacity) {}

InProcessCanBus::Endpoint::Endpoint(Endpoint&& other) noexcept
    : bus_(other.bus_), index_(other.index_), slots_(std::move(other.slots_)), state_(other.state_),
      bus_off_report_pending_(other.bus_off_report_pending_),
      overflow_report_pending_(other.overflow_report_pending_),
      bus_off_until_ns_(other.bus_off_until_ns_), restart_pending_(other.restart_pending_) {}

bool InProcessCanBus::Endpoint::enqueue(const can_frame& frame, std::int64_t deliver_at_ns,
                                        std::uint64_t sequence) noexcept {
  for (Slot& slot : slots_) {
    if (!slot.used) {
      slot = Slot{frame, deliver_at_ns, sequence, true};
      return true;
    }
  }
  return false;
}

CanIoStatus InProcessCanBus::Endpoint::send(const can_frame& frame) noexcept {
  if (!is_valid_data_frame(frame)) return CanIoStatus::kInvalidFrame;
  if (restart_pending_ && bus_->now_ns_ < bus_off_until_ns_) {
    ++bus_->counts_.refused_bus_off;
    return CanIoStatus::kBusOff;
  }
  bus_->broadcast(index_, frame);
  return CanIoStatus::kOk;
}

CanIoStatus InProcessCanBus::Endpoint::report(const can_frame& error_frame, std::int64_t at_ns,
                                              CanReceived& out) noexcept {
  out.frame = error_frame;
  out.timestamp_ns = at_ns;
  out.error = decode_error_frame(error_frame);
  state_ = next_bus_state(state_, out.error);
  return CanIoStatus::kBusError;
}

CanIoStatus InProcessCanBus::Endpoint::receive(CanReceived& out) noexcept {
  const std::int64_t now = bus_->now_ns_;
  if (bus_off_report_pending_) {
    bus_off_report_pending_ = false;
    return report(make_bus_off_error_frame(), now, out);
  }
  if (restart_pending_ && now >= bus_off_until_ns_) {
    restart_pending_ = false;
    return report(make_restarted_error_frame(), bus_off_until_ns_, out);
  }
  if (overflow_report_pending_) {
    overflow_report_pending_ = false;
    return report(make_rx_overflow_error_frame(), now, out);
  }
  Slot* earliest = nullptr;
  for (Slot& slot : slots_) {
    if (!slot.used || slot.deliver_at_ns > now) continue;
    if (earliest == nullptr || slot.deliver_at_ns < earliest->deliver_at_ns ||
        (slot.deliver_at_ns == earliest->deliver_at_ns && slot.sequence < earliest->sequence)) {
      earliest = &slot;
    }
  }
  if (earliest == nullptr) return CanIoStatus::kWouldBlock;
  out.frame = earliest->frame;
  out.timestamp_ns = earliest->deliver_at_ns;
  earliest->used = false;
  return CanIoStatus::kOk;
}

}  // namespace hitch::can
