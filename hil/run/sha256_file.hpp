#pragma once
#include <optional>
#include <string>

namespace hitch::hil {

// Lower-case hex SHA-256 of a file's bytes (OpenSSL's EVP interface); empty when unreadable.
std::optional<std::string> sha256_file(const std::string& path);

}  // namespace hitch::hil
