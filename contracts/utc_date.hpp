#pragma once
// A UTC calendar date as NMEA receivers print it (RMC, ZDA): what the HIL's emulated receivers
// write and the vehicle's GPS driver reads.
#include <cstdint>

namespace hitch::contracts {

struct UtcDate {
  std::uint16_t year = 0;  // two-digit years: 80..99 -> 19xx, 00..79 -> 20xx
  std::uint8_t month = 0;
  std::uint8_t day = 0;
  friend bool operator==(const UtcDate&, const UtcDate&) = default;
};

}  // namespace hitch::contracts
