#include "hil/scenario/utc_time.hpp"

namespace hitch::hil {
namespace {
constexpr std::int64_t kNsPerDay = 86'400LL * 1'000'000'000LL;
}

contracts::UtcDate utc_date_of_day(std::int64_t days_since_epoch) noexcept {
  const std::int64_t z = days_since_epoch + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t day_of_era = z - era * 146097;
  const std::int64_t year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36524 - day_of_era / 146096) / 365;
  const std::int64_t day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
  const std::int64_t mp = (5 * day_of_year + 2) / 153;
  const std::int64_t day = day_of_year - (153 * mp + 2) / 5 + 1;
  const std::int64_t month = mp < 10 ? mp + 3 : mp - 9;
  const std::int64_t year = year_of_era + era * 400 + (month <= 2 ? 1 : 0);
  return {static_cast<std::uint16_t>(year), static_cast<std::uint8_t>(month), static_cast<std::uint8_t>(day)};
}

std::int64_t days_since_epoch_of(const contracts::UtcDate& date) noexcept {
  const std::int64_t year = static_cast<std::int64_t>(date.year) - (date.month <= 2 ? 1 : 0);
  const std::int64_t era = (year >= 0 ? year : year - 399) / 400;
  const std::int64_t year_of_era = year - era * 400;
  const std::int64_t month = date.month;
  const std::int64_t day_of_year = (153 * (month > 2 ? month - 3 : month + 9) + 2) / 5 + date.day - 1;
  const std::int64_t day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;
}

UtcInstant utc_instant_of(std::uint64_t unix_time_at_zero_s, std::int64_t simulated_ns) noexcept {
  // Integer nanoseconds: exact for any run, so the bytes written do not depend on rounding.
  const std::int64_t unix_ns = static_cast<std::int64_t>(unix_time_at_zero_s) * 1'000'000'000LL + simulated_ns;
  std::int64_t day = unix_ns / kNsPerDay;
  std::int64_t ns_of_day = unix_ns % kNsPerDay;
  if (ns_of_day < 0) {
    ns_of_day += kNsPerDay;
    --day;
  }
  return {utc_date_of_day(day), static_cast<double>(ns_of_day) * 1e-9};
}

}  // namespace hitch::hil

namespace hitch::hil {

std::optional<std::uint64_t> parse_start_utc(std::string_view text) noexcept {
  // 0123456789012345678
  // YYYY-MM-DDTHH:MM:SSZ
  if (text.size() != 20 || text[4] != '-' || text[7] != '-' || text[10] != 'T' || text[13] != ':' || text[16] != ':' ||
      text[19] != 'Z') {
    return std::nullopt;
  }
  const auto number = [&text](std::size_t at, std::size_t digits, unsigned& out) {
    out = 0;
    for (std::size_t i = at; i < at + digits; ++i) {
      if (text[i] < '0' || text[i] > '9') return false;
      out = out * 10U + static_cast<unsigned>(text[i] - '0');
    }
    return true;
  };
  unsigned year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  if (!number(0, 4, year) || !number(5, 2, month) || !number(8, 2, day) || !number(11, 2, hour) ||
      !number(14, 2, minute) || !number(17, 2, second)) {
    return std::nullopt;
  }
  if (year < 1980 || year > 2079 || month < 1 || month > 12 || day < 1 || hour > 23 || minute > 59 || second > 59) {
    return std::nullopt;
  }
  const contracts::UtcDate date{static_cast<std::uint16_t>(year), static_cast<std::uint8_t>(month), static_cast<std::uint8_t>(day)};
  const std::int64_t days = days_since_epoch_of(date);
  if (utc_date_of_day(days) != date) return std::nullopt;  // 31 April, 29 February of 2023, ...
  return static_cast<std::uint64_t>(days * 86400 + hour * 3600 + minute * 60 + second);
}

}  // namespace hitch::hil
