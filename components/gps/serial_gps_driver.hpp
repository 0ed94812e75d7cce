#pragma once
// The serial RTK receiver driver: opens the configured device (serial_port.hpp), frames and
// parses what it sends, hands each accepted sentence to a sink and counts each refused one by
// reason. On end of file, a read error (EIO from an unplugged USB receiver) or a line that
// stays open but sends nothing for silence_timeout, it closes the line and reopens it with
// exponential backoff. Two ways to read:
// - polled (the default; the HIL's lockstep): poll() reads whatever is there, sentences are
//   stamped with poll's `now` and nothing reads a clock, so lockstep replays stay bit-exact;
// - arrival-stamped (stamp_at_arrival, the vehicle): a reader thread, off the real-time one,
//   blocks on the line, stamps each sentence with CLOCK_MONOTONIC when the read that completed
//   it returned, and does every open and reopen; poll() only takes the stamped sentences from a
//   lock-free queue. At 1 m/s a fix stamped at the next 20-50 ms tick instead of its arrival
//   is 2-5 cm off, as large as the RTK weights.
// After configure() nothing on poll's side allocates.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "components/gps/nmea_framer.hpp"
#include "components/gps/nmea_types.hpp"
#include "components/gps/receiver_fix.hpp"
#include "components/gps/serial_port.hpp"
#include "framework/runtime/spsc_queue.hpp"

namespace hitch::gps {

struct SerialGpsConfig {
  std::string device_path;  // e.g. /dev/ttyACM0 or a udev symlink such as /dev/gps-tractor
  int baud = 115200;        // 9600 ... 921600
  std::chrono::nanoseconds reconnect_initial_backoff = std::chrono::milliseconds(100);
  std::chrono::nanoseconds reconnect_max_backoff = std::chrono::seconds(5);
  std::size_t max_bytes_per_poll = 16384;  // bounds one poll's work
  // A line open but silent this long is closed and reopened (zero: never).
  std::chrono::nanoseconds silence_timeout = std::chrono::seconds(2);
  bool stamp_at_arrival = false;  // a reader thread stamps sentences on CLOCK_MONOTONIC
};

enum class SerialGpsConfigError : std::uint8_t {
  kNone, kEmptyDevicePath, kUnsupportedBaud, kBadBackoff, kZeroReadBudget, kBadSilenceTimeout
};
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
  std::uint64_t silent_reopens = 0;   // closed because nothing arrived for silence_timeout
  std::uint64_t lines_dropped = 0;    // the reader thread's queue was full (poll too rare)
  int last_error_number = 0;  // errno of the last failed open or read
  const char* last_failed_step = "";  // the call that failed last ("open", "TIOCEXCL", ...)

  std::uint64_t rejected_for(NmeaStatus status) const noexcept { return rejected[static_cast<std::size_t>(status)]; }
  std::uint64_t rejected_total() const noexcept;
};

class SerialGpsDriver {
 public:
  explicit SerialGpsDriver(SerialCalls& calls = kernel_serial_calls()) noexcept;
  ~SerialGpsDriver();
  SerialGpsDriver(const SerialGpsDriver&) = delete;
  SerialGpsDriver& operator=(const SerialGpsDriver&) = delete;

  SerialGpsConfigError configure(SerialGpsConfig config);
  // With stamp_at_arrival: starts the reader thread (stopped by the destructor or the next
  // configure()). Without it poll() hands over nothing; tests drive read_once() instead.
  void start_reader();

  // Polled: connects if due, then reads at most max_bytes_per_poll bytes. Arrival-stamped:
  // hands over what the reader thread stamped. sink may be null.
  void poll(std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept;

  // One pass of the reader thread (open if due, wait up to wait_ms for bytes, read, stamp,
  // check for silence); the thread calls it in a loop, tests call it directly with a script.
  void read_once(int wait_ms) noexcept;

  bool connected() const noexcept;
  std::chrono::nanoseconds next_connect_attempt() const noexcept { return next_connect_attempt_; }
  const SerialGpsCounters& counters() const noexcept { return counters_; }
  const ReceiverFixTracker& fix() const noexcept { return fix_; }

 private:
  struct StampedLine {
    FramedLineKind kind = FramedLineKind::kComplete;
    std::uint8_t length = 0;
    std::array<char, kMaxSentenceChars> text{};
    std::int64_t at_ns = 0;
  };
  // What the reader thread counts; poll() copies it into counters_.
  struct ReaderCounts {
    std::atomic<std::uint64_t> garbage_bytes{0}, connects{0}, open_failures{0}, end_of_file{0}, read_errors{0},
        silent_reopens{0}, lines_dropped{0};
    std::atomic<int> last_error_number{0};
    std::atomic<const char*> last_failed_step{""};
    std::atomic<bool> connected{false};
  };

  void on_line(const FramedLine& line, std::chrono::nanoseconds at, NmeaSentenceSink* sink) noexcept;
  void disconnect(std::chrono::nanoseconds now) noexcept;
  void schedule_reconnect(std::chrono::nanoseconds now) noexcept;
  void poll_port(std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept;
  void take_stamped_lines(NmeaSentenceSink* sink) noexcept;
  void push_line(FramedLineKind kind, std::string_view text, std::int64_t at_ns) noexcept;
  void reader_disconnect(std::chrono::nanoseconds now) noexcept;
  void stop_reader() noexcept;

  SerialGpsConfig config_;
  SerialPort port_;
  NmeaFramer framer_;
  ReceiverFixTracker fix_;
  SerialGpsCounters counters_;
  Sentence sentence_;
  std::array<std::uint8_t, 1024> read_buffer_{};
  std::chrono::nanoseconds backoff_{0};
  std::chrono::nanoseconds next_connect_attempt_{std::chrono::nanoseconds::min()};
  std::chrono::nanoseconds last_bytes_at_{0};
  // Arrival-stamped reading.
  std::unique_ptr<rt::SpscQueue<StampedLine>> lines_;
  ReaderCounts reader_;
  std::thread reader_thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace hitch::gps
