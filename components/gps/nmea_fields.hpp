#pragma once
// Strict parsers for the field formats of NMEA 0183. Each returns false when the field is
// malformed and leaves an empty field as std::nullopt; none allocates or throws.
#include <cstdint>
#include <optional>
#include <string_view>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps::fields {

// [+-]digits[.digits] (or .digits), no exponent, no "inf"/"nan"; correctly rounded.
bool decimal(std::string_view field, double& value_out) noexcept;
bool optional_decimal(std::string_view field, std::optional<double>& out) noexcept;
// As optional_decimal, but refuses a sign (DOPs, speeds, ages, sigmas).
bool optional_unsigned_decimal(std::string_view field, std::optional<double>& out) noexcept;
// Decimal digits only, at most max_value.
bool optional_unsigned(std::string_view field, std::uint32_t max_value, std::optional<std::uint32_t>& out) noexcept;

// hhmmss[.s...] with hh < 24, mm < 60, ss <= 60, up to 9 fraction digits.
bool optional_time(std::string_view field, std::optional<UtcTime>& out) noexcept;
// ddmmyy; a real calendar day (leap years counted).
bool optional_date(std::string_view field, std::optional<UtcDate>& out) noexcept;
// month 1..12 and day within it, leap years counted.
bool is_calendar_date(unsigned year, unsigned month, unsigned day) noexcept;

// ddmm.mmmm (latitude, degree_digits 2) or dddmm.mmmm (longitude, 3) and its hemisphere
// letter, as signed decimal degrees. Integer degrees plus decimal minutes / 60, the minutes
// parsed as one correctly rounded decimal, so the 8-decimal minutes of RTK receivers keep
// their 1e-10 degree resolution. Both fields empty: nullopt; one of them empty: malformed.
bool optional_coordinate(std::string_view value, std::string_view hemisphere, bool is_latitude,
                         std::optional<double>& degrees_out) noexcept;

// A single letter among allowed, or empty.
bool optional_letter(std::string_view field, std::string_view allowed, std::optional<char>& out) noexcept;

}  // namespace hitch::gps::fields
