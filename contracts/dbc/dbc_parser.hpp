#pragma once
// A strict parser for the DBC subset hitch uses. Understood: VERSION, NS_, BS_, BU_, BO_,
// SG_ (Intel and Motorola, signed and unsigned), CM_ (network, node, message, signal),
// BA_DEF_ / BA_DEF_DEF_ (skipped), BA_ (GenMsgCycleTime and HitchTimeoutMs on messages;
// others skipped), VAL_ / VAL_TABLE_ / BO_TX_BU_ (skipped). Refused with the line number:
// unknown keywords, 29-bit ids, multiplexed or float signals, signals that overlap or leave
// the payload, undeclared nodes, duplicates, and an AliveCounter or Checksum signal of the
// wrong shape (docs/can.md).
#include <cstddef>
#include <string>
#include <string_view>

#include "contracts/dbc/can_database.hpp"

namespace hitch::can_bus {

struct DbcParseResult {
  bool ok = false;
  std::size_t line = 0;  // 1-based line of the first error
  std::string message;   // what is wrong there
};

DbcParseResult parse_dbc(std::string_view text, CanDatabase& out);

// Reads and parses a file; on failure `error` reads "path:line: message".
bool load_dbc_file(const std::string& path, CanDatabase& out, std::string& error);

}  // namespace hitch::can_bus
