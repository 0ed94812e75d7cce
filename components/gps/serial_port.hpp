#pragma once
// A serial line opened the way a GNSS receiver needs it: termios raw mode (no echo, no line
// editing, no CR/LF translation), 8N1, the configured baud, non-blocking reads.
#include <cstddef>
#include <cstdint>
#include <span>

namespace hitch::gps {

// The termios speeds hitch accepts, B9600 to B921600.
bool is_supported_baud(int baud) noexcept;

struct SerialReadResult {
  enum class Kind : std::uint8_t { kData, kWouldBlock, kEndOfFile, kError };
  Kind kind = Kind::kWouldBlock;
  std::size_t bytes = 0;  // for kData
  int error_number = 0;   // errno for kError
};

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // 0 on success, else the errno of the failing call (EINVAL for an unsupported baud).
  int open(const char* device_path, int baud) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  // One non-blocking read. VMIN is 1, so a 0-byte read means end of file or hang-up, never
  // "no data yet" (that is EAGAIN).
  SerialReadResult read_some(std::span<std::uint8_t> buffer) noexcept;

 private:
  int fd_ = -1;
};

}  // namespace hitch::gps
