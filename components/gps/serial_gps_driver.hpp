#pragma once
// The serial RTK receiver driver: opens the configured device in raw mode, reads whatever
// bytes are there on each poll, frames and parses them, hands each accepted sentence to a
// sink and counts each refused one by reason. On end of file or a read error it closes the
// line and reopens it with exponential backoff; time is an input (poll's `now`), never read
// from a clock here, so lockstep replays stay bit-exact. After configure() nothing allocates.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "components/gps/nmea_framer.hpp"
#include "components/gps/nmea_types.hpp"
#include "components/gps/receiver_fix.hpp"
#include "components/gps/serial_port.hpp"

namespace hitch::gps {

struct SerialGpsConfig {
  std::string device_path;  // e.g. /dev/ttyACM0 or a udev symlink such as /dev/gps-tractor
  int baud = 115200;        // 9600 ... 921600
  std::chrono::nanoseconds reconnect_initial_backoff = std::chrono::milliseconds(100);
  std::chrono::nanoseconds reconnect_max_backoff = std::chrono::seconds(5);
  std::size_t max_bytes_per_poll = 16384;  // bounds one poll's work
};

enum class SerialGpsConfigError : std::uint8_t { kNone, kEmptyDevicePath, kUnsupportedBaud, kBadBackoff, kZeroReadBudget };
std::string_view describe(SerialGpsConfigError error) noexcept;

class NmeaSentenceSink {
 public:
  virtual void on_sentence(const Sentence& sentence, std::chrono::nanoseconds received_at) noexcept = 0;

 protected:
  ~NmeaSentenceSink() = default;
};

struct SerialGpsCounters {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kNmeaStatusCount> rejected{};  // indexed by NmeaStatus
  std::array<std::uint64_t, kNmeaWarningCount> warnings{};  // accepted in spite of, by NmeaWarning
  std::uint64_t encapsulated = 0;                           // valid '!' sentences, not decoded
  std::uint64_t garbage_bytes = 0;                          // bytes outside any sentence
  std::uint64_t connects = 0;
  std::uint64_t open_failures = 0;
  std::uint64_t end_of_file = 0;
  std::uint64_t read_errors = 0;
  int last_error_number = 0;  // errno of the last failed open or read

  std::uint64_t rejected_for(NmeaStatus status) const noexcept { return rejected[static_cast<std::size_t>(status)]; }
  std::uint64_t rejected_total() const noexcept;
};

class SerialGpsDriver {
 public:
  SerialGpsConfigError configure(SerialGpsConfig config);

  // Connects if due, then reads at most max_bytes_per_poll bytes. sink may be null.
  void poll(std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept;

  bool connected() const noexcept { return port_.is_open(); }
  std::chrono::nanoseconds next_connect_attempt() const noexcept { return next_connect_attempt_; }
  const SerialGpsCounters& counters() const noexcept { return counters_; }
  const ReceiverFixTracker& fix() const noexcept { return fix_; }

 private:
  void on_line(const FramedLine& line, std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept;
  void disconnect(std::chrono::nanoseconds now) noexcept;
  void schedule_reconnect(std::chrono::nanoseconds now) noexcept;

  SerialGpsConfig config_;
  SerialPort port_;
  NmeaFramer framer_;
  ReceiverFixTracker fix_;
  SerialGpsCounters counters_;
  Sentence sentence_;
  std::array<std::uint8_t, 1024> read_buffer_{};
  std::chrono::nanoseconds backoff_{0};
  std::chrono::nanoseconds next_connect_attempt_{std::chrono::nanoseconds::min()};
};

}  // namespace hitch::gps
