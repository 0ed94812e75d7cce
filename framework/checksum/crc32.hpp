#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320): the checksum MCAP uses for chunks, the
// data section and the summary, and the record log for every record. Incremental:
// crc = crc32_update(crc, bytes) from crc = 0.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace hitch::checksum {

std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size) noexcept;
inline std::uint32_t crc32(std::string_view bytes) noexcept { return crc32_update(0, bytes.data(), bytes.size()); }

}  // namespace hitch::checksum
