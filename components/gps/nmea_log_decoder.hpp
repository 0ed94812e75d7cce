#pragma once
// `hitch gps decode`: an NMEA log (one sentence a line, as receivers write and GPSD's test
// logs hold) to one JSON object a line per accepted sentence, and a count of refused lines by
// reason. Lines starting with '#' (GPSD's log headers) and blank lines are counted apart.
// Off the real-time path: this allocates freely.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps {

struct NmeaLogSummary {
  std::uint64_t lines = 0;
  std::uint64_t accepted = 0;
  std::uint64_t encapsulated = 0;  // valid '!' sentences (AIS), not decoded
  std::uint64_t comment_or_blank = 0;
  std::array<std::uint64_t, kNmeaStatusCount> rejected{};  // indexed by NmeaStatus
  std::array<std::uint64_t, kNmeaWarningCount> warnings{};  // accepted sentences, by NmeaWarning

  std::uint64_t rejected_for(NmeaStatus status) const noexcept { return rejected[static_cast<std::size_t>(status)]; }
  std::uint64_t rejected_total() const noexcept;
};

// One line of JSON: type, talker, then the fields this sentence carries (time, date, lat,
// lon in degrees, alt_m, fix_quality, sats, hdop, speed_mps, track_deg, ...), and, when the
// sentence was accepted in spite of departures from NMEA 0183, "warnings": ["bad date", ...].
std::string sentence_to_json(const Sentence& sentence);

NmeaLogSummary decode_nmea_log(std::istream& in, std::ostream& json_out);

// "N lines: A accepted, R rejected, C comment or blank", then one "  reason: count" line per
// rejection reason (all of them, zeros included, so scripts can read a fixed shape), then
// "  valid, not decoded (!): E" and one "  warning <what>: count" line per warning.
void print_summary(const NmeaLogSummary& summary, std::ostream& out);

}  // namespace hitch::gps
