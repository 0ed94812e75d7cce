#include "components/gps/serial_port.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

namespace hitch::gps {
namespace {

struct BaudSpeed {
  int baud;
  speed_t speed;
};

constexpr BaudSpeed kBauds[] = {{9600, B9600},     {19200, B19200},   {38400, B38400},   {57600, B57600},
                                {115200, B115200}, {230400, B230400}, {460800, B460800}, {921600, B921600}};

bool find_speed(int baud, speed_t& speed) noexcept {
  for (const auto& entry : kBauds) {
    if (entry.baud == baud) {
      speed = entry.speed;
      return true;
    }
  }
  return false;
}

int syscall_result(int r) noexcept { return r < 0 ? -errno : r; }

constexpr tcflag_t kNoSoftwareFlowControl = IXON | IXOFF | IXANY;

// The settings hitch needs, as tcgetattr reports them back.
bool kept(const termios& wanted, const termios& got) noexcept {
  constexpr tcflag_t kCflags = CSIZE | CSTOPB | PARENB | CRTSCTS | CLOCAL | CREAD;
  constexpr tcflag_t kIflags = kNoSoftwareFlowControl | ICRNL | INLCR | IGNCR | ISTRIP;
  constexpr tcflag_t kLflags = ICANON | ECHO | ISIG | IEXTEN;
  return (got.c_cflag & kCflags) == (wanted.c_cflag & kCflags) && (got.c_iflag & kIflags) == (wanted.c_iflag & kIflags) &&
         (got.c_lflag & kLflags) == (wanted.c_lflag & kLflags) && (got.c_oflag & OPOST) == (wanted.c_oflag & OPOST) &&
         ::cfgetispeed(&got) == ::cfgetispeed(&wanted) && ::cfgetospeed(&got) == ::cfgetospeed(&wanted) &&
         got.c_cc[VMIN] == wanted.c_cc[VMIN] && got.c_cc[VTIME] == wanted.c_cc[VTIME];
}

}  // namespace

int KernelSerialCalls::open(const char* path) noexcept {
  return syscall_result(::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
}
void KernelSerialCalls::close(int fd) noexcept {
  if (fd >= 0) ::close(fd);
}
int KernelSerialCalls::set_exclusive(int fd) noexcept { return syscall_result(::ioctl(fd, TIOCEXCL)); }
int KernelSerialCalls::get_attributes(int fd, termios& tio) noexcept { return syscall_result(::tcgetattr(fd, &tio)); }
int KernelSerialCalls::set_attributes(int fd, const termios& tio) noexcept { return syscall_result(::tcsetattr(fd, TCSANOW, &tio)); }
int KernelSerialCalls::flush(int fd) noexcept { return syscall_result(::tcflush(fd, TCIOFLUSH)); }
long KernelSerialCalls::read(int fd, std::uint8_t* buffer, std::size_t size) noexcept {
  const ssize_t n = ::read(fd, buffer, size);
  return n < 0 ? -errno : static_cast<long>(n);
}
int KernelSerialCalls::wait_readable(int fd, int timeout_ms) noexcept {
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -errno;
  return r;
}
std::int64_t KernelSerialCalls::monotonic_ns() noexcept {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

SerialCalls& kernel_serial_calls() noexcept {
  static KernelSerialCalls calls;
  return calls;
}

bool is_supported_baud(int baud) noexcept {
  speed_t speed{};
  return find_speed(baud, speed);
}

SerialPort::~SerialPort() { close(); }

int SerialPort::open(const char* device_path, int baud) noexcept {
  close();
  speed_t speed{};
  failed_step_ = "baud";
  if (!find_speed(baud, speed)) return EINVAL;
  failed_step_ = "open";
  const int fd = calls_->open(device_path);
  if (fd < 0) return -fd;
  auto fail = [&](const char* step, int error) {
    failed_step_ = step;
    calls_->close(fd);
    return error;
  };
  int r = calls_->set_exclusive(fd);
  if (r < 0) return fail("TIOCEXCL", -r);
  termios tio{};
  if ((r = calls_->get_attributes(fd, tio)) < 0) return fail("tcgetattr", -r);
  ::cfmakeraw(&tio);
  tio.c_iflag &= ~kNoSoftwareFlowControl;
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) return fail("cfsetspeed", EINVAL);
  if ((r = calls_->set_attributes(fd, tio)) < 0) return fail("tcsetattr", -r);
  termios back{};
  if ((r = calls_->get_attributes(fd, back)) < 0) return fail("tcgetattr", -r);
  if (!kept(tio, back)) return fail("tcsetattr read-back", EIO);
  if ((r = calls_->flush(fd)) < 0) return fail("tcflush", -r);
  failed_step_ = "";
  fd_ = fd;
  return 0;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    calls_->close(fd_);
    fd_ = -1;
  }
}

SerialReadResult SerialPort::read_some(std::span<std::uint8_t> buffer) noexcept {
  if (fd_ < 0) return {SerialReadResult::Kind::kError, 0, EBADF};
  const long n = calls_->read(fd_, buffer.data(), buffer.size());
  if (n > 0) return {SerialReadResult::Kind::kData, static_cast<std::size_t>(n), 0};
  if (n == 0) return {SerialReadResult::Kind::kEndOfFile, 0, 0};
  if (n == -EAGAIN || n == -EWOULDBLOCK || n == -EINTR) return {SerialReadResult::Kind::kWouldBlock, 0, 0};
  return {SerialReadResult::Kind::kError, 0, static_cast<int>(-n)};
}

}  // namespace hitch::gps
