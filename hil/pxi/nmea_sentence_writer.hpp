#pragma once
// Writes the NMEA 0183 sentences a serial RTK receiver sends (GGA, RMC, GST) into a caller's
// buffer, with the '*hh' checksum and "\r\n". Written apart from the vehicle's NMEA parser
// (components/gps), checksum included, so that a parser bug shows up in the HIL. Latitude and longitude in minutes with 8 decimals
// (about 0.02 mm), as Trimble's high-precision GGA; formatted from integers so that rounding
// never writes 60 minutes and the bytes are the same on every platform. No allocation.
#include <cstddef>
#include <cstdint>
#include <span>

#include "contracts/fix_quality.hpp"
#include "contracts/utc_date.hpp"

namespace hitch::hil::pxi {

using contracts::UtcDate;

struct ReceiverEpoch {
  double utc_seconds_of_day = 0.0;  // the measurement epoch, centiseconds are written
  UtcDate date{};
  bool has_position = true;        // false: a receiver without a fix (empty fields, quality 0)
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_msl_m = 0.0;
  double geoid_separation_m = 0.0;
  contracts::FixQuality quality = contracts::FixQuality::kRtkFixed;
  std::uint8_t satellites = 0;
  double hdop = 0.0;
  double correction_age_s = 0.0;   // written for DGPS and RTK fixes
  double speed_mps = 0.0;
  double track_deg = 0.0;
  double sigma_m = 0.0;            // GST: 1-sigma horizontal per axis; altitude twice that
};

// Each returns the sentence's length (with "\r\n"), or 0 if `out` is too small.
std::size_t write_gga(const ReceiverEpoch& epoch, std::span<char> out) noexcept;
std::size_t write_rmc(const ReceiverEpoch& epoch, std::span<char> out) noexcept;
std::size_t write_gst(const ReceiverEpoch& epoch, std::span<char> out) noexcept;

}  // namespace hitch::hil::pxi
