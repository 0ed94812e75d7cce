#include "contracts/dbc/signal_codec.hpp"

#include <cmath>

#include "contracts/dbc/e2e_checksum.hpp"

namespace hitch::can_bus {

namespace {

std::uint64_t load_little_endian(const std::uint8_t (&data)[8]) noexcept {
  std::uint64_t word = 0;
  for (int i = 7; i >= 0; --i) word = (word << 8) | data[i];
  return word;
}

std::uint64_t load_big_endian(const std::uint8_t (&data)[8]) noexcept {
  std::uint64_t word = 0;
  for (int i = 0; i < 8; ++i) word = (word << 8) | data[i];
  return word;
}

void store_little_endian(std::uint64_t word, std::uint8_t (&data)[8]) noexcept {
  for (int i = 0; i < 8; ++i) data[i] = static_cast<std::uint8_t>(word >> (8 * i));
}

void store_big_endian(std::uint64_t word, std::uint8_t (&data)[8]) noexcept {
  for (int i = 0; i < 8; ++i) data[i] = static_cast<std::uint8_t>(word >> (8 * (7 - i)));
}

}  // namespace

std::uint64_t extract_raw(const SignalDef& signal, const std::uint8_t (&data)[8]) noexcept {
  const std::uint64_t word = signal.byte_order == ByteOrder::kIntel ? load_little_endian(data) : load_big_endian(data);
  return (word >> signal.shift) & signal.mask;
}

void insert_raw(const SignalDef& signal, std::uint64_t raw, std::uint8_t (&data)[8]) noexcept {
  const std::uint64_t field = signal.mask << signal.shift;
  if (signal.byte_order == ByteOrder::kIntel) {
    const std::uint64_t word = (load_little_endian(data) & ~field) | ((raw & signal.mask) << signal.shift);
    store_little_endian(word, data);
  } else {
    const std::uint64_t word = (load_big_endian(data) & ~field) | ((raw & signal.mask) << signal.shift);
    store_big_endian(word, data);
  }
}

double raw_to_physical(const SignalDef& signal, std::uint64_t raw) noexcept {
  if (signal.is_signed && signal.length < 64 && (raw >> (signal.length - 1)) != 0) {
    raw |= ~signal.mask;  // sign-extend two's complement
  }
  const double value = signal.is_signed ? static_cast<double>(static_cast<std::int64_t>(raw)) : static_cast<double>(raw);
  return value * signal.scale + signal.offset;
}

bool in_range(const SignalDef& signal, double physical) noexcept {
  if (!signal.has_range()) return true;
  const double slack = 1e-6 * std::fabs(signal.scale);
  return physical >= signal.minimum - slack && physical <= signal.maximum + slack;
}

const char* to_string(EncodeStatus status) noexcept {
  switch (status) {
    case EncodeStatus::kOk: return "ok";
    case EncodeStatus::kOutOfRange: return "out_of_range";
    case EncodeStatus::kNotFinite: return "not_finite";
    case EncodeStatus::kWrongSignalCount: return "wrong_signal_count";
  }
  return "unknown";
}

EncodeStatus physical_to_raw(const SignalDef& signal, double physical, std::uint64_t& raw) noexcept {
  if (!std::isfinite(physical)) return EncodeStatus::kNotFinite;
  if (!in_range(signal, physical)) return EncodeStatus::kOutOfRange;
  const double scaled = std::nearbyint((physical - signal.offset) / signal.scale);
  // The raw range the signal's bits can carry: [-2^(n-1), 2^(n-1)) or [0, 2^n); the powers
  // of two are exact doubles, so the bounds are exact even for 64-bit signals.
  const int bits = signal.length;
  const double lowest = signal.is_signed ? -std::ldexp(1.0, bits - 1) : 0.0;
  const double beyond = signal.is_signed ? std::ldexp(1.0, bits - 1) : std::ldexp(1.0, bits);
  if (!(scaled >= lowest && scaled < beyond)) return EncodeStatus::kOutOfRange;
  raw = signal.is_signed ? static_cast<std::uint64_t>(static_cast<std::int64_t>(scaled)) & signal.mask
                         : static_cast<std::uint64_t>(scaled) & signal.mask;
  return EncodeStatus::kOk;
}

void decode_signals(const MessageDef& message, const can_frame& frame, std::span<double> out) noexcept {
  const std::size_t count = message.signals.size() < out.size() ? message.signals.size() : out.size();
  for (std::size_t i = 0; i < count; ++i) {
    const SignalDef& signal = message.signals[i];
    out[i] = raw_to_physical(signal, extract_raw(signal, frame.data));
  }
}

EncodeStatus encode_message(const MessageDef& message, std::span<const double> physical,
                            std::uint8_t alive_counter, can_frame& out) noexcept {
  if (physical.size() != message.signals.size()) return EncodeStatus::kWrongSignalCount;
  can_frame frame{};
  frame.can_id = message.id;
  frame.len = message.dlc;
  for (std::size_t i = 0; i < message.signals.size(); ++i) {
    const int index = static_cast<int>(i);
    if (index == message.checksum_index) continue;
    std::uint64_t raw = 0;
    if (index == message.counter_index) {
      raw = alive_counter & 0x0Fu;
    } else if (const EncodeStatus status = physical_to_raw(message.signals[i], physical[i], raw); status != EncodeStatus::kOk) {
      return status;
    }
    insert_raw(message.signals[i], raw, frame.data);
  }
  if (message.checksum_index >= 0) {
    insert_raw(message.signals[static_cast<std::size_t>(message.checksum_index)], message_checksum(message, frame), frame.data);
  }
  out = frame;
  return EncodeStatus::kOk;
}

}  // namespace hitch::can_bus
