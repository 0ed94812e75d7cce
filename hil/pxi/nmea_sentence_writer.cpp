#include "hil/pxi/nmea_sentence_writer.hpp"

#include <cmath>
#include <cstdio>


namespace hitch::hil::pxi {
namespace {

constexpr long long kUnitsPerMinute = 100'000'000;  // 8 decimals of a minute
constexpr long long kUnitsPerDegree = 60 * kUnitsPerMinute;

struct Angle {
  long long degrees;
  long long minutes;
  long long fraction;
  char hemisphere;
};

Angle split(double value_deg, char positive, char negative) noexcept {
  const long long units = std::llround(std::abs(value_deg) * static_cast<double>(kUnitsPerDegree));
  return {units / kUnitsPerDegree, (units % kUnitsPerDegree) / kUnitsPerMinute, units % kUnitsPerMinute,
          value_deg < 0.0 ? negative : positive};
}

struct Clock {
  int hour, minute, second, centisecond;
};

Clock split_time(double seconds_of_day) noexcept {
  long long cs = std::llround(seconds_of_day * 100.0) % (24LL * 3600 * 100);
  if (cs < 0) cs += 24LL * 3600 * 100;
  return {static_cast<int>(cs / 360000), static_cast<int>(cs / 6000 % 60), static_cast<int>(cs / 100 % 60),
          static_cast<int>(cs % 100)};
}

char rmc_mode(contracts::FixQuality quality) noexcept {
  switch (quality) {
    case contracts::FixQuality::kRtkFixed: return 'R';
    case contracts::FixQuality::kRtkFloat: return 'F';
    case contracts::FixQuality::kDgps: return 'D';
    case contracts::FixQuality::kGps:
    case contracts::FixQuality::kPps: return 'A';
    case contracts::FixQuality::kEstimated: return 'E';
    default: return 'N';
  }
}

// NMEA 0183: the XOR of every byte between '$' and '*'.
std::uint8_t checksum(const char* body, std::size_t length) noexcept {
  std::uint8_t sum = 0;
  for (std::size_t i = 0; i < length; ++i) sum = static_cast<std::uint8_t>(sum ^ static_cast<unsigned char>(body[i]));
  return sum;
}

// Appends "*hh\r\n" over the body after '$'; 0 if it does not fit.
std::size_t finish(std::span<char> out, int body_length) noexcept {
  if (body_length <= 0 || static_cast<std::size_t>(body_length) + 5 >= out.size()) return 0;
  const auto length = static_cast<std::size_t>(body_length);
  const std::uint8_t sum = checksum(out.data() + 1, length - 1);
  const int tail = std::snprintf(out.data() + length, out.size() - length, "*%02X\r\n", sum);
  return tail == 5 ? length + 5 : 0;
}

int fits(int written, std::span<char> out) noexcept {
  return written > 0 && static_cast<std::size_t>(written) < out.size() ? written : -1;
}

}  // namespace

std::size_t write_gga(const ReceiverEpoch& e, std::span<char> out) noexcept {
  const Clock t = split_time(e.utc_seconds_of_day);
  int n = 0;
  if (!e.has_position || e.quality == contracts::FixQuality::kInvalid) {
    n = std::snprintf(out.data(), out.size(), "$GNGGA,%02d%02d%02d.%02d,,,,,0,%02u,,,,,,,", t.hour, t.minute, t.second,
                      t.centisecond, static_cast<unsigned>(e.satellites));
    return finish(out, fits(n, out));
  }
  const Angle lat = split(e.lat_deg, 'N', 'S');
  const Angle lon = split(e.lon_deg, 'E', 'W');
  const bool corrected = e.quality == contracts::FixQuality::kDgps || e.quality == contracts::FixQuality::kRtkFixed ||
                         e.quality == contracts::FixQuality::kRtkFloat;
  char age[16] = "";
  if (corrected) std::snprintf(age, sizeof age, "%.1f,0000", e.correction_age_s);
  else std::snprintf(age, sizeof age, ",");
  n = std::snprintf(out.data(), out.size(),
                    "$GNGGA,%02d%02d%02d.%02d,%02lld%02lld.%08lld,%c,%03lld%02lld.%08lld,%c,%d,%02u,%.1f,%.3f,M,%.3f,M,%s",
                    t.hour, t.minute, t.second, t.centisecond, lat.degrees, lat.minutes, lat.fraction, lat.hemisphere,
                    lon.degrees, lon.minutes, lon.fraction, lon.hemisphere, static_cast<int>(e.quality),
                    static_cast<unsigned>(e.satellites), e.hdop, e.alt_msl_m, e.geoid_separation_m, age);
  return finish(out, fits(n, out));
}

std::size_t write_rmc(const ReceiverEpoch& e, std::span<char> out) noexcept {
  const Clock t = split_time(e.utc_seconds_of_day);
  int n = 0;
  if (!e.has_position || e.quality == contracts::FixQuality::kInvalid) {
    n = std::snprintf(out.data(), out.size(), "$GNRMC,%02d%02d%02d.%02d,V,,,,,,,%02u%02u%02u,,,N", t.hour, t.minute,
                      t.second, t.centisecond, static_cast<unsigned>(e.date.day), static_cast<unsigned>(e.date.month),
                      static_cast<unsigned>(e.date.year % 100));
    return finish(out, fits(n, out));
  }
  const Angle lat = split(e.lat_deg, 'N', 'S');
  const Angle lon = split(e.lon_deg, 'E', 'W');
  const double knots = e.speed_mps * 3600.0 / 1852.0;
  n = std::snprintf(out.data(), out.size(),
                    "$GNRMC,%02d%02d%02d.%02d,A,%02lld%02lld.%08lld,%c,%03lld%02lld.%08lld,%c,%.3f,%.2f,%02u%02u%02u,,,%c",
                    t.hour, t.minute, t.second, t.centisecond, lat.degrees, lat.minutes, lat.fraction, lat.hemisphere,
                    lon.degrees, lon.minutes, lon.fraction, lon.hemisphere, knots, e.track_deg,
                    static_cast<unsigned>(e.date.day), static_cast<unsigned>(e.date.month),
                    static_cast<unsigned>(e.date.year % 100), rmc_mode(e.quality));
  return finish(out, fits(n, out));
}

std::size_t write_gst(const ReceiverEpoch& e, std::span<char> out) noexcept {
  const Clock t = split_time(e.utc_seconds_of_day);
  const double s = e.sigma_m;
  const int n = std::snprintf(out.data(), out.size(), "$GNGST,%02d%02d%02d.%02d,%.3f,%.3f,%.3f,0.0,%.3f,%.3f,%.3f",
                              t.hour, t.minute, t.second, t.centisecond, s, s, s, s, s, 2.0 * s);
  return finish(out, fits(n, out));
}

}  // namespace hitch::hil::pxi
