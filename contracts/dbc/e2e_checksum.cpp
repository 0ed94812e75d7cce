#include "contracts/dbc/e2e_checksum.hpp"

#include <array>

namespace hitch::can_bus {

namespace {

constexpr std::array<std::uint8_t, 256> make_table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned byte = 0; byte < 256; ++byte) {
    unsigned crc = byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x80u) != 0 ? ((crc << 1) ^ 0x1Du) & 0xFFu : (crc << 1) & 0xFFu;
    table[byte] = static_cast<std::uint8_t>(crc);
  }
  return table;
}

constexpr std::array<std::uint8_t, 256> kTable = make_table();

std::uint8_t step(std::uint8_t crc, std::uint8_t byte) noexcept { return kTable[crc ^ byte]; }

}  // namespace

std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t length) noexcept {
  std::uint8_t crc = 0xFF;
  for (std::size_t i = 0; i < length; ++i) crc = step(crc, data[i]);
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

std::uint8_t message_checksum(const MessageDef& message, const can_frame& frame) noexcept {
  const std::size_t checksum_byte = message.signals[static_cast<std::size_t>(message.checksum_index)].start_bit / 8u;
  std::uint8_t crc = 0xFF;
  crc = step(crc, static_cast<std::uint8_t>(message.id & 0xFFu));
  crc = step(crc, static_cast<std::uint8_t>((message.id >> 8) & 0x07u));
  const std::size_t length = frame.len < 8 ? frame.len : 8;
  for (std::size_t i = 0; i < length; ++i) {
    if (i != checksum_byte) crc = step(crc, frame.data[i]);
  }
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

}  // namespace hitch::can_bus
