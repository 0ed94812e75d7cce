#pragma once
// The shared secret of operator commands. The file holds the key as hex text (at least 32
// bytes, 64 hex digits); it must be a regular file owned by the reading user and readable by
// that user only (no group or other permission bits), as ssh treats private keys.
#include <cstdint>
#include <string>
#include <vector>

namespace hitch::operator_io {

inline constexpr std::size_t kMinKeyBytes = 32;

struct CommandKey {
  std::vector<std::uint8_t> bytes;
};

// False with a reason ("key file K: readable by group or others (mode 0644); chmod 600 K").
bool load_key_file(const std::string& path, CommandKey& key, std::string& error);
// Creates a new random key of kMinKeyBytes bytes with mode 0600; refuses to overwrite.
bool create_key_file(const std::string& path, std::string& error);

}  // namespace hitch::operator_io
