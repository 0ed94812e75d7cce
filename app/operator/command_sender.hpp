#pragma once
// `hitch command ...`: signs one operator command, publishes it and waits for the verdicts of
// the processes that take commands (the vehicle graph, the standby supervisor: each answers
// with an accepted/refused event for that sequence number). Accepted only if every one is.
#include <cstdint>
#include <string>

#include "components/operator/command_auth.hpp"
#include "framework/dds/dds_settings.hpp"

namespace hitch::operator_io {

struct CommandRequest {
  hitch_msg_OperatorCommandKind kind = hitch_msg_COMMAND_STOP;
  std::string mode;                 // for COMMAND_REQUEST_MODE
  std::string operator_id = "operator";
  double timeout_s = 5;             // for discovery plus the verdict
};

struct CommandOutcome {
  enum class Result : std::uint8_t { kAccepted, kRefused, kNoSupervisor, kNoVerdict, kError };
  Result result = Result::kError;
  std::string text;  // each answering process's verdict, "source: text" a line, or what went wrong
  std::uint64_t sequence_number = 0;
};

// Parses "engage", "resume", "ack", "stop", "mode"; false for anything else.
bool parse_command_kind(const std::string& word, hitch_msg_OperatorCommandKind& kind) noexcept;

// The command's sequence number is the wall clock in nanoseconds: strictly increasing across
// invocations without a state file (a clock stepped back is refused as stale, visibly).
CommandOutcome send_operator_command(const dds::DdsSettings& settings, const CommandKey& key, const CommandRequest& request);

}  // namespace hitch::operator_io
