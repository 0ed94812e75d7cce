#pragma once
// A serial line opened the way a GNSS receiver needs it: exclusive (TIOCEXCL, so ModemManager
// or gpsd cannot open it too), termios raw mode (no echo, no line editing, no CR/LF
// translation, no software flow control in either direction: IXON, IXOFF, IXANY cleared), 8N1,
// the configured baud, non-blocking reads. The settings are read back after tcsetattr (which
// succeeds when any one of them took), and both queues are flushed, so the first bytes read
// are the receiver's, not what sat in the driver's buffer since the last close.
//
// Every call goes through SerialCalls (one member per system call, errors as -errno), so the
// driver's reactions to EIO, a silent line or a line that comes back are tested against a
// script.
#include <poll.h>
#include <termios.h>

#include <cstddef>
#include <cstdint>
#include <span>

namespace hitch::gps {

class SerialCalls {
 public:
  virtual ~SerialCalls() = default;
  virtual int open(const char* path) noexcept = 0;  // O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC
  virtual void close(int fd) noexcept = 0;
  virtual int set_exclusive(int fd) noexcept = 0;   // ioctl(TIOCEXCL)
  virtual int get_attributes(int fd, termios& tio) noexcept = 0;
  virtual int set_attributes(int fd, const termios& tio) noexcept = 0;  // TCSANOW
  virtual int flush(int fd) noexcept = 0;           // tcflush(TCIOFLUSH)
  virtual long read(int fd, std::uint8_t* buffer, std::size_t size) noexcept = 0;
  // poll(POLLIN): > 0 readable (or hung up), 0 on timeout, -errno.
  virtual int wait_readable(int fd, int timeout_ms) noexcept = 0;
  virtual std::int64_t monotonic_ns() noexcept = 0;
};

class KernelSerialCalls final : public SerialCalls {
 public:
  int open(const char* path) noexcept override;
  void close(int fd) noexcept override;
  int set_exclusive(int fd) noexcept override;
  int get_attributes(int fd, termios& tio) noexcept override;
  int set_attributes(int fd, const termios& tio) noexcept override;
  int flush(int fd) noexcept override;
  long read(int fd, std::uint8_t* buffer, std::size_t size) noexcept override;
  int wait_readable(int fd, int timeout_ms) noexcept override;
  std::int64_t monotonic_ns() noexcept override;
};

SerialCalls& kernel_serial_calls() noexcept;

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
  explicit SerialPort(SerialCalls& calls = kernel_serial_calls()) noexcept : calls_(&calls) {}
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // 0 on success, else the errno of the failing call (EINVAL for an unsupported baud, EIO
  // when the line did not keep the settings); failed_step() names the call.
  int open(const char* device_path, int baud) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }
  const char* failed_step() const noexcept { return failed_step_; }

  // One non-blocking read. VMIN is 1, so a 0-byte read means end of file or hang-up, never
  // "no data yet" (that is EAGAIN).
  SerialReadResult read_some(std::span<std::uint8_t> buffer) noexcept;
  // Blocks up to timeout_ms for bytes (the reader thread, never the real-time one).
  int wait_readable(int timeout_ms) noexcept { return calls_->wait_readable(fd_, timeout_ms); }
  SerialCalls& calls() noexcept { return *calls_; }

 private:
  SerialCalls* calls_;
  int fd_ = -1;
  const char* failed_step_ = "";
};

}  // namespace hitch::gps
