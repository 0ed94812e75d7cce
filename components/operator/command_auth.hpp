#pragma once
// Who may command: an operator command is accepted only if its HMAC-SHA256 tag, computed with
// the shared key over the command's canonical bytes, is right; its sequence number is above
// the last one accepted from that operator; it was issued recently; and its values are in
// range. DDS Security is not in Debian's Cyclone DDS; docs/security.md gives the threat model.
#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "components/operator/key_file.hpp"
#include "operator_command.h"

namespace hitch::operator_io {

using OperatorCommand = hitch_msg_OperatorCommand;

enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kBadTag,         // HMAC mismatch: wrong key, or the content was changed on the way
  kStaleSequence,  // sequence number not above the last accepted one (a replay)
  kExpired,        // issued longer ago than max_age_s, or too far in the future
  kOutOfRange,     // unknown kind, unknown mode name, unterminated text
};

const char* to_string(CommandVerdict verdict) noexcept;

// The kind field as received: any 32-bit value may arrive, and loading an out-of-range value
// as the enum type is undefined behaviour, so it is read as an integer until checked.
std::uint32_t raw_kind(const OperatorCommand& command) noexcept;
// "engage", "resume", "ack", "stop", "mode", or "unknown" for a value out of range.
const char* kind_name(std::uint32_t raw) noexcept;

// The signed bytes: a version tag, then every field but the tag in a fixed little-endian
// layout, so sender and receiver agree whatever the compiler's struct padding.
std::array<std::uint8_t, 32> command_tag(const CommandKey& key, const OperatorCommand& command);
void sign_command(const CommandKey& key, OperatorCommand& command);

// A supervisor::Mode name the operator may request ("COOPERATIVE", ...).
bool is_requestable_mode(const char* name) noexcept;

// CLOCK_REALTIME in ns: the clock command stamps (issued_unix_ns) are written and judged on.
std::int64_t unix_time_ns() noexcept;

struct CommandPolicy {
  double max_age_s = 10;         // a command older than this is refused
  double max_future_s = 2;       // clocks of operator and vehicle differ by less than this
};

class CommandVerifier {
 public:
  CommandVerifier(CommandKey key, CommandPolicy policy) : key_(std::move(key)), policy_(policy) {}
  // Checks range, tag, age and sequence in that order; on acceptance the operator's
  // sequence number is remembered.
  CommandVerdict verify(const OperatorCommand& command, std::int64_t now_unix_ns);
  std::uint64_t last_sequence(const std::string& operator_id) const;

 private:
  CommandKey key_;
  CommandPolicy policy_;
  std::map<std::string, std::uint64_t> last_sequence_;
};

}  // namespace hitch::operator_io
