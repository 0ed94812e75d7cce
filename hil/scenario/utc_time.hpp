#pragma once
// UTC calendar arithmetic for a scenario's start_utc and the emulated receivers: the date and
// time of day of a Unix time,
// without the C library's time zone state (deterministic, allocation-free, no leap seconds:
// UTC as NMEA receivers print it).
#include <cstdint>
#include <optional>
#include <string_view>

#include "contracts/utc_date.hpp"

namespace hitch::hil {

// 2024-06-12 10:00:00 UTC: the emulated receivers' default start. After 2017, so gpsd (which
// takes an earlier NMEA date for a GPS week rollover and adds 1024 weeks) dates fixes right.
inline constexpr std::uint64_t kDefaultStartUtcUnixS = 1718186400;

// Days since 1970-01-01 to the proleptic Gregorian date (H. Hinnant's civil_from_days).
contracts::UtcDate utc_date_of_day(std::int64_t days_since_epoch) noexcept;
// The inverse; month 1..12, day 1..31 (not checked here).
std::int64_t days_since_epoch_of(const contracts::UtcDate& date) noexcept;

struct UtcInstant {
  contracts::UtcDate date;
  double seconds_of_day = 0.0;
};
UtcInstant utc_instant_of(std::uint64_t unix_time_at_zero_s, std::int64_t simulated_ns) noexcept;

}  // namespace hitch::hil

namespace hitch::hil {

// "YYYY-MM-DDTHH:MM:SSZ" (ISO 8601, UTC, whole seconds), years 1980 to 2079 (the span NMEA's
// two-digit RMC year names without doubt), a real calendar day. nullopt otherwise.
std::optional<std::uint64_t> parse_start_utc(std::string_view text) noexcept;

}  // namespace hitch::hil
