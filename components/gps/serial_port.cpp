#include "components/gps/serial_port.hpp"

#include <cerrno>
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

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

}  // namespace

bool is_supported_baud(int baud) noexcept {
  speed_t speed{};
  return find_speed(baud, speed);
}

SerialPort::~SerialPort() { close(); }

int SerialPort::open(const char* device_path, int baud) noexcept {
  close();
  speed_t speed{};
  if (!find_speed(baud, speed)) return EINVAL;
  const int fd = ::open(device_path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return errno;
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int error = errno;
    ::close(fd);
    return error;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 || ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int error = errno;
    ::close(fd);
    return error;
  }
  fd_ = fd;
  return 0;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

SerialReadResult SerialPort::read_some(std::span<std::uint8_t> buffer) noexcept {
  if (fd_ < 0) return {SerialReadResult::Kind::kError, 0, EBADF};
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n > 0) return {SerialReadResult::Kind::kData, static_cast<std::size_t>(n), 0};
  if (n == 0) return {SerialReadResult::Kind::kEndOfFile, 0, 0};
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return {SerialReadResult::Kind::kWouldBlock, 0, 0};
  return {SerialReadResult::Kind::kError, 0, errno};
}

}  // namespace hitch::gps
