#pragma once
// A sentence's comma-separated fields as views into the line (internal to the parser).
#include <array>
#include <cstddef>
#include <string_view>

namespace hitch::gps::detail {

// GSV, the widest sentence decoded, has 20 data fields (4 satellites and the NMEA 4.10 signal
// id); the address is field 0.
inline constexpr std::size_t kMaxFields = 21;

struct FieldList {
  std::array<std::string_view, kMaxFields> fields{};
  std::size_t count = 0;  // including the address
  std::string_view operator[](std::size_t index) const noexcept { return index < count ? fields[index] : std::string_view{}; }
  std::size_t data_fields() const noexcept { return count - 1; }
};

}  // namespace hitch::gps::detail
