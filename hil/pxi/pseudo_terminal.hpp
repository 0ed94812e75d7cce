#pragma once
// A pseudo-terminal pair standing where a serial RTK receiver's USB/UART line stands: the HIL
// writes receiver output into the master, hitch's SerialGpsDriver opens the slave path as it
// would /dev/ttyACM0. The HIL keeps its own slave descriptor open in raw mode, so bytes written
// before the driver connects (or while it reconnects) are neither echoed nor CR-translated by the
// default line discipline, and the master never sees the hang-up of a closing driver.
#include <string>

#include "hil/pxi/byte_sink.hpp"

namespace hitch::hil::pxi {

class PseudoTerminal final : public ByteSink {
 public:
  PseudoTerminal() = default;
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  bool open(std::string& error);
  void close() noexcept;
  bool is_open() const noexcept { return master_ >= 0; }
  const std::string& slave_path() const noexcept { return slave_path_; }

  // Non-blocking write into the master; a full line buffer takes fewer bytes.
  std::size_t write(std::span<const char> bytes) noexcept override;

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

}  // namespace hitch::hil::pxi
