#include "hil/pxi/node_frame_sender.hpp"

#include <cmath>
#include <span>

#include "contracts/dbc/signal_codec.hpp"

namespace hitch::hil::pxi {

std::string NodeFrameSender::configure(const can_bus::CanDatabase& database, std::string_view message_name) {
  auto error = configure(database, message_name, 0);
  grid_anchored_ = false;
  return error;
}

std::string NodeFrameSender::configure(const can_bus::CanDatabase& database, std::string_view message_name,
                                       std::int64_t first_due_ns) {
  message_ = database.find(message_name);
  if (message_ == nullptr) return "the DBC has no message " + std::string(message_name);
  if (message_->cycle_time_ms == 0) return std::string(message_name) + " has no GenMsgCycleTime";
  if (message_->signals.size() > kMaxSignals) return std::string(message_name) + " has more than 8 signals";
  period_ns_ = std::int64_t{message_->cycle_time_ms} * 1'000'000;
  first_due_ns_ = first_due_ns;
  grid_anchored_ = true;
  cycles_taken_ = 0;
  alive_counter_ = 0;
  values_.fill(0.0);
  counts_ = NodeSendCounts{};
  return {};
}

int NodeFrameSender::signal(std::string_view name) const noexcept {
  return message_ == nullptr ? -1 : message_->signal_index(name);
}

void NodeFrameSender::set(int signal_index, double physical) noexcept {
  if (message_ == nullptr || signal_index < 0 || static_cast<std::size_t>(signal_index) >= message_->signals.size()) {
    return;
  }
  values_[static_cast<std::size_t>(signal_index)] = physical;
}

bool NodeFrameSender::due(std::int64_t now_ns) const noexcept {
  return !grid_anchored_ || now_ns >= first_due_ns_ + cycles_taken_ * period_ns_;
}

// Cycle n is due at first_due_ns_ + n * period_ns_; cycles missed between two calls collapse
// into one, and the grid resumes after now_ns.
bool NodeFrameSender::take_due_cycle(std::int64_t now_ns) noexcept {
  if (!due(now_ns)) return false;
  if (!grid_anchored_) {
    first_due_ns_ = now_ns;
    grid_anchored_ = true;
  }
  cycles_taken_ = (now_ns - first_due_ns_) / period_ns_ + 1;
  return true;
}

bool NodeFrameSender::send_if_due(can::CanTransport& transport, std::int64_t now_ns) noexcept {
  return take_due_cycle(now_ns) && send(transport);
}

bool NodeFrameSender::skip_if_due(std::int64_t now_ns) noexcept { return take_due_cycle(now_ns); }

bool NodeFrameSender::send(can::CanTransport& transport) noexcept {
  const std::size_t count = message_->signals.size();
  std::array<double, kMaxSignals> physical{};
  for (std::size_t i = 0; i < count; ++i) {
    const auto& signal = message_->signals[i];
    const double value = values_[i];
    if (!std::isfinite(value)) {
      ++counts_.not_finite;
      return false;
    }
    const bool outside = signal.has_range() && (value < signal.minimum || value > signal.maximum);
    if (outside) ++counts_.clamped;
    physical[i] = !outside ? value : value < signal.minimum ? signal.minimum : signal.maximum;
  }
  can_frame frame{};
  if (can_bus::encode_message(*message_, std::span<const double>(physical.data(), count), alive_counter_, frame) !=
      can_bus::EncodeStatus::kOk) {
    ++counts_.encode_errors;
    return false;
  }
  if (transport.send(frame) != can::CanIoStatus::kOk) {
    ++counts_.send_refused;
    return false;
  }
  alive_counter_ = static_cast<std::uint8_t>((alive_counter_ + 1) % 16);
  ++counts_.sent;
  return true;
}

}  // namespace hitch::hil::pxi
