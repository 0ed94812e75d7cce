#pragma once
// End-to-end protection of every hitch message, in the style of AUTOSAR E2E profile 1:
// CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF) over the 11-bit id
// (low byte, then high byte: the "data id" of profile 1) and then every payload byte except
// the checksum byte itself, in order. The 4-bit alive counter is covered by the CRC, so a
// corrupted counter is caught as a checksum fault.
#include <linux/can.h>

#include <cstddef>
#include <cstdint>

#include "contracts/dbc/can_database.hpp"

namespace hitch::can_bus {

// Check value: crc8_sae_j1850("123456789") == 0x4B.
std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t length) noexcept;

// The checksum the message's Checksum signal must carry; the message must have one.
std::uint8_t message_checksum(const MessageDef& message, const can_frame& frame) noexcept;

}  // namespace hitch::can_bus
