#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hil/pxi/byte_sink.hpp"
#include "hil/pxi/pseudo_terminal.hpp"

namespace hitch::hil::pxi {

FileByteSink::~FileByteSink() { close(); }

bool FileByteSink::open(const std::string& path, std::string& error) {
  close();
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  failed_ = false;
  return true;
}

std::size_t FileByteSink::write(std::span<const char> bytes) noexcept {
  if (file_ == nullptr) return 0;
  const std::size_t n = std::fwrite(bytes.data(), 1, bytes.size(), file_);
  if (n != bytes.size()) failed_ = true;
  return n;
}

bool FileByteSink::close() noexcept {
  if (file_ == nullptr) return !failed_;
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  return !failed_;
}

PseudoTerminal::~PseudoTerminal() { close(); }

bool PseudoTerminal::open(std::string& error) {
  close();
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  char name[128];
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0 || ::ptsname_r(master_, name, sizeof name) != 0) {
    error = std::string("cannot create a pseudo-terminal: ") + std::strerror(errno);
    close();
    return false;
  }
  slave_path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  termios tio{};
  if (slave_ < 0 || ::tcgetattr(slave_, &tio) != 0) {
    error = "cannot open " + slave_path_ + ": " + std::strerror(errno);
    close();
    return false;
  }
  ::cfmakeraw(&tio);
  if (::tcsetattr(slave_, TCSANOW, &tio) != 0) {
    error = "cannot set " + slave_path_ + " raw: " + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

void PseudoTerminal::close() noexcept {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

std::size_t PseudoTerminal::write(std::span<const char> bytes) noexcept {
  std::size_t taken = 0;
  while (master_ >= 0 && taken < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + taken, bytes.size() - taken);
    if (n > 0) {
      taken += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EAGAIN: the line buffer is full; the caller counts the rest as lost
    }
  }
  return taken;
}

}  // namespace hitch::hil::pxi
