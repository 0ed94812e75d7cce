#pragma once
// Signal and message encode/decode driven by the parsed DBC. No allocation, no exceptions:
// a decode is two loads, a shift, a mask and a multiply-add per signal.
#include <linux/can.h>

#include <cstdint>
#include <span>

#include "contracts/dbc/can_database.hpp"

namespace hitch::can_bus {

// The raw (unscaled, unsigned) bits of a signal from an 8-byte payload.
std::uint64_t extract_raw(const SignalDef& signal, const std::uint8_t (&data)[8]) noexcept;
// Writes the raw bits of a signal into the payload, leaving every other bit alone.
void insert_raw(const SignalDef& signal, std::uint64_t raw, std::uint8_t (&data)[8]) noexcept;

// raw * scale + offset, with the raw value sign-extended for signed signals.
double raw_to_physical(const SignalDef& signal, std::uint64_t raw) noexcept;

// Inside the DBC [min|max] (always, if the signal has no range). The bounds get a millionth
// of a scale step of slack, so that a value written at a bound decodes inside it although
// raw * scale rounds.
bool in_range(const SignalDef& signal, double physical) noexcept;

enum class EncodeStatus : std::uint8_t {
  kOk,
  kOutOfRange,     // outside the DBC [min|max], or not representable in the signal's bits
  kNotFinite,      // NaN or infinity
  kWrongSignalCount,
};

const char* to_string(EncodeStatus status) noexcept;

// The raw bits nearest to a physical value; refuses values the signal cannot carry.
EncodeStatus physical_to_raw(const SignalDef& signal, double physical, std::uint64_t& raw) noexcept;

// Every signal of the message in DBC order, physical units. `out` needs one entry per signal.
void decode_signals(const MessageDef& message, const can_frame& frame, std::span<double> out) noexcept;

// Builds a frame from one physical value per signal (the AliveCounter and Checksum entries
// are ignored: the counter comes from `alive_counter`, the checksum is computed last).
EncodeStatus encode_message(const MessageDef& message, std::span<const double> physical,
                            std::uint8_t alive_counter, can_frame& out) noexcept;

}  // namespace hitch::can_bus
