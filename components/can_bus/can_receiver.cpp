#include "components/can_bus/can_receiver.hpp"

#include "contracts/dbc/e2e_checksum.hpp"
#include "contracts/dbc/signal_codec.hpp"

namespace hitch::can_bus {

const char* to_string(ChecksumVerdict verdict) noexcept {
  switch (verdict) {
    case ChecksumVerdict::kOk: return "ok";
    case ChecksumVerdict::kMismatch: return "mismatch";
    case ChecksumVerdict::kNotChecked: return "not_checked";
  }
  return "unknown";
}

const char* to_string(CounterVerdict verdict) noexcept {
  switch (verdict) {
    case CounterVerdict::kOk: return "ok";
    case CounterVerdict::kFirst: return "first";
    case CounterVerdict::kRepeat: return "repeat";
    case CounterVerdict::kSkip: return "skip";
    case CounterVerdict::kNotChecked: return "not_checked";
  }
  return "unknown";
}

const char* to_string(FrameFault fault) noexcept {
  switch (fault) {
    case FrameFault::kNone: return "none";
    case FrameFault::kUnknownId: return "unknown_id";
    case FrameFault::kNotStandard: return "not_standard_data_frame";
    case FrameFault::kBadDlc: return "bad_dlc";
    case FrameFault::kBadChecksum: return "bad_checksum";
    case FrameFault::kCounterRepeat: return "counter_repeat";
    case FrameFault::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

void MessageReceiver::configure(const MessageDef& message, std::int64_t timeout_ns) {
  message_ = &message;
  timeout_ns_ = timeout_ns;
  values_.assign(message.signals.size(), 0.0);
  scratch_.assign(message.signals.size(), 0.0);
  has_value_ = false;
  stale_ = true;
  has_counter_reference_ = false;
  counts_ = MessageFaultCounts{};
}

bool MessageReceiver::is_stale(std::int64_t now_ns) const noexcept {
  if (!has_value_) return true;
  return timeout_ns_ > 0 && now_ns - last_valid_ns_ > timeout_ns_;
}

void MessageReceiver::check_timeout(std::int64_t now_ns) noexcept {
  if (!stale_ && is_stale(now_ns)) {
    stale_ = true;
    ++counts_.timeouts;
    has_counter_reference_ = false;  // the sender may have rebooted: resynchronise
  }
}

FrameCheck MessageReceiver::on_frame(const can_frame& frame, std::int64_t now_ns) noexcept {
  FrameCheck check;
  check_timeout(now_ns);
  const MessageDef& message = *message_;
  if (frame.len != message.dlc) {
    ++counts_.bad_dlc;
    check.fault = FrameFault::kBadDlc;
    return check;
  }
  decode_signals(message, frame, scratch_);
  if (message.checksum_index >= 0) {
    const auto expected = static_cast<double>(message_checksum(message, frame));
    check.checksum = scratch_[static_cast<std::size_t>(message.checksum_index)] == expected ? ChecksumVerdict::kOk
                                                                                             : ChecksumVerdict::kMismatch;
    if (check.checksum == ChecksumVerdict::kMismatch) {
      ++counts_.bad_checksum;
      check.fault = FrameFault::kBadChecksum;
      return check;
    }
  }
  std::uint8_t counter = 0;
  if (message.counter_index >= 0) {
    counter = static_cast<std::uint8_t>(scratch_[static_cast<std::size_t>(message.counter_index)]);
    if (!has_counter_reference_) {
      check.counter = CounterVerdict::kFirst;
    } else {
      const unsigned step = (counter - last_counter_) & 0x0Fu;  // must advance by 1 mod 16
      check.counter = step == 1 ? CounterVerdict::kOk : step == 0 ? CounterVerdict::kRepeat : CounterVerdict::kSkip;
    }
    if (check.counter == CounterVerdict::kRepeat) {
      ++counts_.counter_repeat;
      check.fault = FrameFault::kCounterRepeat;
      return check;
    }
  }
  for (std::size_t i = 0; i < message.signals.size(); ++i) {
    const SignalDef& signal = message.signals[i];
    if (!in_range(signal, scratch_[i])) {
      ++counts_.out_of_range;
      check.fault = FrameFault::kOutOfRange;
      check.out_of_range_signal = static_cast<int>(i);
      return check;
    }
  }
  if (check.counter == CounterVerdict::kSkip) {
    ++counts_.counter_skip;
    counts_.frames_lost += ((counter - last_counter_) & 0x0Fu) - 1u;
  }
  if (message.counter_index >= 0) {
    last_counter_ = counter;
    has_counter_reference_ = true;
  }
  for (std::size_t i = 0; i < values_.size(); ++i) values_[i] = scratch_[i];
  has_value_ = true;
  stale_ = false;
  last_valid_ns_ = now_ns;
  ++counts_.accepted;
  return check;
}

void CanReceiverSet::configure(const CanDatabase& database, std::int64_t default_timeout_ns) {
  database_ = &database;
  receivers_.assign(database.messages.size(), MessageReceiver{});
  for (std::size_t i = 0; i < database.messages.size(); ++i) {
    const MessageDef& message = database.messages[i];
    std::int64_t timeout_ns = default_timeout_ns;
    if (message.timeout_ms > 0) {
      timeout_ns = std::int64_t{message.timeout_ms} * 1'000'000;
    } else if (message.cycle_time_ms > 0) {
      timeout_ns = 3 * std::int64_t{message.cycle_time_ms} * 1'000'000;
    }
    receivers_[i].configure(message, timeout_ns);
  }
  counts_ = ReceiverSetCounts{};
}

const MessageReceiver* CanReceiverSet::receiver_for(const can_frame& frame) const noexcept {
  if ((frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 || database_ == nullptr) return nullptr;
  const int index = database_->message_index(frame.can_id & CAN_SFF_MASK);
  return index < 0 ? nullptr : &receivers_[static_cast<std::size_t>(index)];
}

FrameCheck CanReceiverSet::on_frame(const can_frame& frame, std::int64_t now_ns) noexcept {
  FrameCheck check;
  if ((frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) {
    ++counts_.not_standard;
    check.fault = FrameFault::kNotStandard;
    return check;
  }
  const int index = database_ == nullptr ? -1 : database_->message_index(frame.can_id & CAN_SFF_MASK);
  if (index < 0) {
    ++counts_.unknown_id;
    check.fault = FrameFault::kUnknownId;
    return check;
  }
  return receivers_[static_cast<std::size_t>(index)].on_frame(frame, now_ns);
}

void CanReceiverSet::check_timeouts(std::int64_t now_ns) noexcept {
  for (MessageReceiver& receiver : receivers_) receiver.check_timeout(now_ns);
}

const MessageReceiver* CanReceiverSet::find(std::uint32_t id) const noexcept {
  const int index = database_ == nullptr ? -1 : database_->message_index(id);
  return index < 0 ? nullptr : &receivers_[static_cast<std::size_t>(index)];
}

}  // namespace hitch::can_bus
