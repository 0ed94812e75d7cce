#pragma once
// Decodes a candump log against a CAN database: one JSON line per record on `out`, with the
// decoded signals and the receivers' verdicts (DLC, checksum, counter, range, staleness), and
// a summary of every fault and every malformed line on `summary`. Used by `hitch can decode`.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>

#include "contracts/dbc/can_database.hpp"
#include "framework/can/candump_log.hpp"

namespace hitch::can_bus {

struct CandumpDecodeSummary {
  std::uint64_t records = 0;
  std::uint64_t accepted = 0;
  std::uint64_t error_frames = 0;
  std::map<std::string, std::uint64_t> faults;      // by reason: bad_checksum, counter_skip, ...
  std::map<std::string, std::uint64_t> bad_lines;   // by candump parse status
  std::uint64_t first_bad_line = 0;                 // line number of the first malformed line
  bool read_error = false;
};

// Timeouts as CanReceiverSet::configure (DBC attributes, else default_timeout_ns).
CandumpDecodeSummary decode_candump_log(hitch::can::CandumpReader& reader, const CanDatabase& database,
                                        std::int64_t default_timeout_ns, std::ostream& out, std::ostream& diagnostics);

void print_summary(const CandumpDecodeSummary& summary, std::ostream& err);

}  // namespace hitch::can_bus
