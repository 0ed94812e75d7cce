#include "components/operator/command_auth.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <time.h>

#include <cstring>
#include <vector>

#include "contracts/mode.hpp"

namespace hitch::operator_io {

namespace {

constexpr char kVersionTag[8] = {'H', 'I', 'T', 'C', 'H', 'C', 'M', '1'};

void append_le(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

template <std::size_t N>
void append_text(std::vector<std::uint8_t>& out, const char (&text)[N]) {
  out.insert(out.end(), text, text + N);
}

template <std::size_t N>
bool terminated(const char (&text)[N]) noexcept {
  return std::memchr(text, '\0', N) != nullptr;
}

}  // namespace

std::int64_t unix_time_ns() noexcept {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

const char* to_string(CommandVerdict verdict) noexcept {
  switch (verdict) {
    case CommandVerdict::kAccepted: return "accepted";
    case CommandVerdict::kBadTag: return "bad_tag";
    case CommandVerdict::kStaleSequence: return "stale_sequence";
    case CommandVerdict::kExpired: return "expired";
    case CommandVerdict::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

std::uint32_t raw_kind(const OperatorCommand& command) noexcept {
  static_assert(sizeof(command.kind) == sizeof(std::uint32_t));
  std::uint32_t raw = 0;
  std::memcpy(&raw, &command.kind, sizeof(raw));
  return raw;
}

const char* kind_name(std::uint32_t raw) noexcept {
  switch (raw) {
    case hitch_msg_COMMAND_ENGAGE: return "engage";
    case hitch_msg_COMMAND_RESUME: return "resume";
    case hitch_msg_COMMAND_ACKNOWLEDGE: return "ack";
    case hitch_msg_COMMAND_STOP: return "stop";
    case hitch_msg_COMMAND_REQUEST_MODE: return "mode";
    default: return "unknown";
  }
}

std::array<std::uint8_t, 32> command_tag(const CommandKey& key, const OperatorCommand& command) {
  std::vector<std::uint8_t> content(kVersionTag, kVersionTag + sizeof(kVersionTag));
  append_text(content, command.operator_id);
  append_le(content, command.sequence_number, 8);
  append_le(content, static_cast<std::uint64_t>(command.issued_unix_ns), 8);
  append_le(content, raw_kind(command), 4);
  append_text(content, command.mode);
  std::array<std::uint8_t, 32> tag{};
  unsigned int length = 0;
  HMAC(EVP_sha256(), key.bytes.data(), static_cast<int>(key.bytes.size()), content.data(), content.size(), tag.data(),
       &length);
  return tag;
}

void sign_command(const CommandKey& key, OperatorCommand& command) {
  const auto tag = command_tag(key, command);
  std::memcpy(command.hmac, tag.data(), tag.size());
}

bool is_requestable_mode(const char* name) noexcept {
  for (int i = 0; i < contracts::kModeCount; ++i) {
    if (std::strcmp(name, contracts::to_string(static_cast<contracts::Mode>(i))) == 0) return true;
  }
  return false;
}

CommandVerdict CommandVerifier::verify(const OperatorCommand& command, std::int64_t now_unix_ns) {
  if (!terminated(command.operator_id) || !terminated(command.mode) || command.operator_id[0] == '\0') {
    return CommandVerdict::kOutOfRange;
  }
  const std::uint32_t kind = raw_kind(command);
  if (kind > hitch_msg_COMMAND_REQUEST_MODE) return CommandVerdict::kOutOfRange;
  if (kind == hitch_msg_COMMAND_REQUEST_MODE ? !is_requestable_mode(command.mode) : command.mode[0] != '\0') {
    return CommandVerdict::kOutOfRange;
  }
  const auto expected = command_tag(key_, command);
  if (CRYPTO_memcmp(expected.data(), command.hmac, expected.size()) != 0) return CommandVerdict::kBadTag;
  const double age_s = static_cast<double>(now_unix_ns - command.issued_unix_ns) * 1e-9;
  if (age_s > policy_.max_age_s || age_s < -policy_.max_future_s) return CommandVerdict::kExpired;
  auto last = last_sequence_.find(command.operator_id);
  if (last != last_sequence_.end() && command.sequence_number <= last->second) return CommandVerdict::kStaleSequence;
  last_sequence_[command.operator_id] = command.sequence_number;
  return CommandVerdict::kAccepted;
}

std::uint64_t CommandVerifier::last_sequence(const std::string& operator_id) const {
  const auto last = last_sequence_.find(operator_id);
  return last == last_sequence_.end() ? 0 : last->second;
}

}  // namespace hitch::operator_io
