#include "components/operator/key_file.hpp"

#include <fcntl.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hitch::operator_io {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool load_key_file(const std::string& path, CommandKey& key, std::string& error) {
  const std::string where = "key file " + path + ": ";
  // Open first, then check the opened file, so that the checked file is the one read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    error = where + std::strerror(errno);
    return false;
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    error = where + "not a regular file";
    return false;
  }
  if ((info.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    ::close(fd);
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(info.st_mode & 07777));
    error = where + "readable by group or others (mode " + mode + "); chmod 600 " + path;
    return false;
  }
  if (info.st_uid != ::geteuid()) {
    ::close(fd);
    error = where + "owned by uid " + std::to_string(info.st_uid) + ", not by this user";
    return false;
  }
  char text[1024];
  const ssize_t got = ::read(fd, text, sizeof(text));
  ::close(fd);
  if (got < 0 || got == static_cast<ssize_t>(sizeof(text))) {
    error = where + (got < 0 ? std::string(std::strerror(errno)) : "longer than 1023 bytes");
    return false;
  }
  std::vector<std::uint8_t> bytes;
  int high = -1;
  for (ssize_t i = 0; i < got; ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    const int value = hex_value(c);
    if (value < 0) {
      error = where + "not hex text";
      return false;
    }
    if (high < 0) {
      high = value;
    } else {
      bytes.push_back(static_cast<std::uint8_t>(high * 16 + value));
      high = -1;
    }
  }
  if (high >= 0 || bytes.size() < kMinKeyBytes) {
    error = where + "needs an even number of hex digits, at least " + std::to_string(2 * kMinKeyBytes);
    return false;
  }
  key.bytes = std::move(bytes);
  return true;
}

bool create_key_file(const std::string& path, std::string& error) {
  std::uint8_t bytes[kMinKeyBytes];
  if (RAND_bytes(bytes, sizeof(bytes)) != 1) {
    error = "key file " + path + ": no random bytes from OpenSSL";
    return false;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    error = "key file " + path + ": " + std::strerror(errno);
    return false;
  }
  char text[2 * kMinKeyBytes + 1];
  for (std::size_t i = 0; i < kMinKeyBytes; ++i) std::snprintf(text + 2 * i, 3, "%02x", bytes[i]);
  text[2 * kMinKeyBytes] = '\n';
  const bool written = ::write(fd, text, sizeof(text)) == static_cast<ssize_t>(sizeof(text));
  ::close(fd);
  if (!written) error = "key file " + path + ": write failed";
  return written;
}

}  // namespace hitch::operator_io
