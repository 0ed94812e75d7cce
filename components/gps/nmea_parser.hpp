#pragma once
// NMEA 0183 sentence parser: one line in, a decoded Sentence or the reason it was refused out.
// Checks, in order: length, printable ASCII, '$', the '*hh' checksum, a known talker and
// formatter, then every field of the sentence. No allocation, no exceptions.
#include <cstdint>
#include <string_view>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps {

struct NmeaParseResult {
  NmeaStatus status = NmeaStatus::kOk;
  // 1-based index of the offending field for kMalformedField and kTruncated (the first field
  // missing), 0 otherwise.
  std::uint8_t field = 0;
  bool ok() const noexcept { return status == NmeaStatus::kOk; }
};

// line: one sentence; a trailing "\r\n", "\n" or "\r" is ignored. On failure `out` is left
// in an unspecified but valid state.
NmeaParseResult parse_nmea_sentence(std::string_view line, Sentence& out) noexcept;

// XOR of the characters between '$' and '*' (the body passed here excludes both).
std::uint8_t nmea_checksum(std::string_view body) noexcept;

}  // namespace hitch::gps
