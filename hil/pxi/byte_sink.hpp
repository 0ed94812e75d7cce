#pragma once
// Where the HIL's emulated devices put their bytes: a pseudo-terminal master (what hitch's
// serial driver reads), a log file (the run's .nmea copy), or memory (tests). Never blocks.
#include <cstddef>
#include <cstdio>
#include <span>
#include <string>

namespace hitch::hil::pxi {

class ByteSink {
 public:
  // The number of bytes taken; fewer than given means the rest were lost (counted by the caller).
  virtual std::size_t write(std::span<const char> bytes) noexcept = 0;

 protected:
  ~ByteSink() = default;
};

// Appends to a file through stdio's buffer (opened at set-up; writes do not allocate).
class FileByteSink final : public ByteSink {
 public:
  FileByteSink() = default;
  ~FileByteSink();
  FileByteSink(const FileByteSink&) = delete;
  FileByteSink& operator=(const FileByteSink&) = delete;

  bool open(const std::string& path, std::string& error);
  std::size_t write(std::span<const char> bytes) noexcept override;
  bool close() noexcept;  // false if a write or the final flush failed

 private:
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

}  // namespace hitch::hil::pxi
