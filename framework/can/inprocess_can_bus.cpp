#include "framework/can/inprocess_can_bus.hpp"

namespace hitch::can {

InProcessCanBus::InProcessCanBus(const InProcessCanBusConfig& config) : faults_(config.seed) {
  endpoints_.reserve(config.endpoints);
  for (std::size_t i = 0; i < config.endpoints; ++i) endpoints_.emplace_back(*this, i, config.queue_capacity, config.bus_off);
}

bool InProcessCanBus::inject_bus_off(std::size_t index, std::int64_t duration_ns) noexcept {
  if (index >= endpoints_.size() || duration_ns < 0) return false;
  endpoints_[index].controller_.disturb(now_ns_, duration_ns);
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
    // A controller off the bus takes no part in it: it neither receives nor acknowledges.
    node.controller_.advance(now_ns_);
    if (!node.controller_.on_bus()) continue;
    if (!node.enqueue(on_wire, now_ns_ + fate.delay_ns, sequence)) {
      ++counts_.rx_overflows;
      node.overflow_report_pending_ = true;
    }
  }
}

InProcessCanBus::Endpoint::Endpoint(InProcessCanBus& bus, std::size_t index, std::size_t capacity,
                                    const EmulatedBusOffConfig& bus_off)
    : bus_(&bus), index_(index), slots_(capacity), controller_(bus_off) {}

InProcessCanBus::Endpoint::Endpoint(Endpoint&& other) noexcept
    : bus_(other.bus_), index_(other.index_), slots_(std::move(other.slots_)), state_(other.state_),
      overflow_report_pending_(other.overflow_report_pending_), controller_(other.controller_) {}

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
  controller_.advance(bus_->now_ns_);
  if (!controller_.on_bus()) {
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
  controller_.advance(now);
  can_frame error_frame{};
  std::int64_t at_ns = 0;
  if (controller_.pop_report(error_frame, at_ns)) return report(error_frame, at_ns, out);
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
