#include "components/gps/nmea_fields.hpp"

#include <charconv>
#include <system_error>

namespace hitch::gps::fields {
namespace {

constexpr bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

bool all_digits(std::string_view text) noexcept {
  for (const char c : text) {
    if (!is_digit(c)) return false;
  }
  return !text.empty();
}

unsigned two_digits(std::string_view text, std::size_t at) noexcept {
  return static_cast<unsigned>(text[at] - '0') * 10U + static_cast<unsigned>(text[at + 1] - '0');
}

// Validates the decimal grammar before std::from_chars, which alone would accept exponents,
// "inf" and "nan" in some formats.
bool is_plain_decimal(std::string_view text, bool allow_sign) noexcept {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    if (!allow_sign) return false;
    ++i;
  }
  std::size_t digits = 0;
  while (i < text.size() && is_digit(text[i])) {
    ++i;
    ++digits;
  }
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && is_digit(text[i])) {
      ++i;
      ++digits;
    }
  }
  return digits > 0 && i == text.size();
}

bool convert(std::string_view text, double& value_out) noexcept {
  // from_chars does not take a leading '+'.
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value_out,
                                            std::chars_format::fixed);
  return error == std::errc{} && end == text.data() + text.size();
}

bool is_leap_year(unsigned year) noexcept { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

unsigned days_in_month(unsigned month, unsigned year) noexcept {
  constexpr unsigned kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return month == 2 && is_leap_year(year) ? 29U : kDays[month - 1];
}

}  // namespace

bool decimal(std::string_view field, double& value_out) noexcept {
  return is_plain_decimal(field, true) && convert(field, value_out);
}

bool optional_decimal(std::string_view field, std::optional<double>& out) noexcept {
  out.reset();
  if (field.empty()) return true;
  double value = 0.0;
  if (!decimal(field, value)) return false;
  out = value;
  return true;
}

bool optional_unsigned_decimal(std::string_view field, std::optional<double>& out) noexcept {
  out.reset();
  if (field.empty()) return true;
  double value = 0.0;
  if (!is_plain_decimal(field, false) || !convert(field, value)) return false;
  out = value;
  return true;
}

bool optional_unsigned(std::string_view field, std::uint32_t max_value, std::optional<std::uint32_t>& out) noexcept {
  out.reset();
  if (field.empty()) return true;
  if (!all_digits(field)) return false;
  std::uint32_t value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc{} || end != field.data() + field.size() || value > max_value) return false;
  out = value;
  return true;
}

bool optional_time(std::string_view field, std::optional<UtcTime>& out) noexcept {
  out.reset();
  if (field.empty()) return true;
  if (field.size() < 6 || !all_digits(field.substr(0, 6))) return false;
  UtcTime time;
  const unsigned hour = two_digits(field, 0);
  const unsigned minute = two_digits(field, 2);
  const unsigned second = two_digits(field, 4);
  if (hour > 23 || minute > 59 || second > 60) return false;
  time.hour = static_cast<std::uint8_t>(hour);
  time.minute = static_cast<std::uint8_t>(minute);
  time.second = static_cast<std::uint8_t>(second);
  if (field.size() > 6) {
    const std::string_view fraction = field.substr(7);
    if (field[6] != '.' || fraction.size() > 9) return false;
    if (!fraction.empty() && !all_digits(fraction)) return false;
    std::uint32_t nanosecond = 0;
    for (std::size_t i = 0; i < 9; ++i) {
      nanosecond = nanosecond * 10U + (i < fraction.size() ? static_cast<std::uint32_t>(fraction[i] - '0') : 0U);
    }
    time.nanosecond = nanosecond;
  }
  out = time;
  return true;
}

bool optional_date(std::string_view field, std::optional<UtcDate>& out) noexcept {
  out.reset();
  if (field.empty()) return true;
  if (field.size() != 6 || !all_digits(field)) return false;
  const unsigned day = two_digits(field, 0);
  const unsigned month = two_digits(field, 2);
  const unsigned two_digit_year = two_digits(field, 4);
  const unsigned year = two_digit_year >= 80 ? 1900U + two_digit_year : 2000U + two_digit_year;
  if (!is_calendar_date(year, month, day)) return false;
  out = UtcDate{static_cast<std::uint16_t>(year), static_cast<std::uint8_t>(month), static_cast<std::uint8_t>(day)};
  return true;
}

bool is_calendar_date(unsigned year, unsigned month, unsigned day) noexcept {
  return month >= 1 && month <= 12 && day >= 1 && day <= days_in_month(month, year);
}

bool optional_coordinate(std::string_view value, std::string_view hemisphere, bool is_latitude,
                         std::optional<double>& degrees_out) noexcept {
  degrees_out.reset();
  if (value.empty() && hemisphere.empty()) return true;
  if (value.empty() || hemisphere.size() != 1) return false;
  const char positive = is_latitude ? 'N' : 'E';
  const char negative = is_latitude ? 'S' : 'W';
  if (hemisphere[0] != positive && hemisphere[0] != negative) return false;

  const std::size_t degree_digits = is_latitude ? 2 : 3;
  // Exactly ddmm or dddmm before the point: a shorter integer part is ambiguous.
  if (value.size() < degree_digits + 2 || !all_digits(value.substr(0, degree_digits + 2))) return false;
  const std::string_view minutes_text = value.substr(degree_digits);
  if (minutes_text.size() > 2 && minutes_text[2] != '.') return false;
  if (!is_plain_decimal(minutes_text, false)) return false;

  unsigned whole_degrees = 0;
  for (std::size_t i = 0; i < degree_digits; ++i) whole_degrees = whole_degrees * 10U + static_cast<unsigned>(value[i] - '0');
  double minutes = 0.0;
  if (!convert(minutes_text, minutes) || minutes >= 60.0) return false;

  const double degrees = static_cast<double>(whole_degrees) + minutes / 60.0;
  if (degrees > (is_latitude ? 90.0 : 180.0)) return false;
  degrees_out = hemisphere[0] == negative ? -degrees : degrees;
  return true;
}

bool optional_letter(std::string_view field, std::string_view allowed, std::optional<char>& out) noexcept {
  out.reset();
  if (field.empty()) return true;
  if (field.size() != 1 || allowed.find(field[0]) == std::string_view::npos) return false;
  out = field[0];
  return true;
}

}  // namespace hitch::gps::fields
