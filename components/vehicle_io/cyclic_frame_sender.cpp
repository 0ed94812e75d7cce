#include "components/vehicle_io/cyclic_frame_sender.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "contracts/dbc/signal_codec.hpp"

namespace hitch::vehicle_io {

std::string CyclicFrameSender::configure(const can_bus::CanDatabase& database, std::string_view message_name,
                                         std::int64_t first_due_ns) {
  message_ = database.find(message_name);
  if (message_ == nullptr) return "the DBC has no message " + std::string(message_name);
  if (message_->cycle_time_ms == 0) return std::string(message_name) + " has no GenMsgCycleTime";
  if (message_->signals.size() > kMaxSignals) return std::string(message_name) + " has more than 8 signals";
  period_ns_ = std::int64_t{message_->cycle_time_ms} * 1'000'000;
  next_due_ns_ = first_due_ns;
  counter_ = 0;
  values_.fill(0.0);
  counts_ = CyclicSendCounts{};
  return {};
}

int CyclicFrameSender::signal(std::string_view name) const noexcept {
  return message_ == nullptr ? -1 : message_->signal_index(name);
}

void CyclicFrameSender::set(int signal_index, double physical) noexcept {
  if (signal_index < 0 || static_cast<std::size_t>(signal_index) >= message_->signals.size()) return;
  values_[static_cast<std::size_t>(signal_index)] = physical;
}

void CyclicFrameSender::advance_schedule(std::int64_t now_ns) noexcept {
  if (next_due_ns_ == kAtFirstTick) next_due_ns_ = now_ns;
  if (next_due_ns_ > now_ns) return;
  // The next slot on the grid after now, however many were missed.
  next_due_ns_ += ((now_ns - next_due_ns_) / period_ns_ + 1) * period_ns_;
}

bool CyclicFrameSender::send_if_due(can::CanTransport& transport, std::int64_t now_ns) noexcept {
  if (!due(now_ns)) return false;
  advance_schedule(now_ns);
  return send(transport);
}

bool CyclicFrameSender::skip_if_due(std::int64_t now_ns) noexcept {
  if (!due(now_ns)) return false;
  advance_schedule(now_ns);
  return true;
}

bool CyclicFrameSender::send(can::CanTransport& transport) noexcept {
  const auto& signals = message_->signals;
  std::array<double, kMaxSignals> physical{};
  for (std::size_t i = 0; i < signals.size(); ++i) {
    double v = values_[i];
    if (!std::isfinite(v)) {
      ++counts_.not_finite;
      return false;
    }
    if (signals[i].has_range() && (v < signals[i].minimum || v > signals[i].maximum)) {
      v = std::clamp(v, signals[i].minimum, signals[i].maximum);
      ++counts_.clamped;
    }
    physical[i] = v;
  }
  can_frame frame{};
  if (can_bus::encode_message(*message_, std::span<const double>(physical.data(), signals.size()), counter_, frame) !=
      can_bus::EncodeStatus::kOk) {
    ++counts_.encode_errors;
    return false;
  }
  counts_.last_status = transport.send(frame);
  if (counts_.last_status != can::CanIoStatus::kOk) {
    ++counts_.send_refused;
    return false;
  }
  counter_ = static_cast<std::uint8_t>((counter_ + 1) & 0x0F);
  ++counts_.sent;
  return true;
}

}  // namespace hitch::vehicle_io
