// The serial port and driver against a scripted line (ScriptedSerialCalls): what a receiver
// on a USB or UART line does that a pseudo-terminal never does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <cstring>
#include <string>
#include <thread>

#include "components/gps/serial_gps_driver.hpp"
#include "components/gps/test/nmea_test_support.hpp"
#include "components/gps/test/pseudo_terminal.hpp"

namespace hitch::gps {
namespace {

using namespace std::chrono_literals;

class ScriptedSerialCalls final : public SerialCalls {
 public:
  int open_error = 0;           // -errno for open()
  bool drops_the_baud = false;  // tcsetattr "succeeds" but the line keeps 9600
  std::string pending;          // bytes the receiver has sent and nobody read yet
  int read_error = 0;           // -errno for the next read
  std::int64_t monotonic = 1'000'000'000;

  int opens = 0, open_fds = 0, exclusive_calls = 0, flushes = 0;
  termios applied{};

  int open(const char*) noexcept override {
    if (open_error != 0) return open_error;
    ++opens;
    ++open_fds;
    return 40 + opens;
  }
  void close(int) noexcept override { --open_fds; }
  int set_exclusive(int) noexcept override {
    ++exclusive_calls;
    return 0;
  }
  int get_attributes(int, termios& tio) noexcept override {
    tio = applied;
    if (drops_the_baud && applied.c_cflag != 0) {
      ::cfsetispeed(&tio, B9600);
      ::cfsetospeed(&tio, B9600);
    }
    return 0;
  }
  int set_attributes(int, const termios& tio) noexcept override {
    applied = tio;
    return 0;
  }
  int flush(int) noexcept override {
    ++flushes;
    pending.clear();  // what sat in the driver's buffer is gone
    return 0;
  }
  long read(int, std::uint8_t* buffer, std::size_t size) noexcept override {
    if (read_error != 0) {
      const int e = read_error;
      read_error = 0;
      return e;
    }
    if (pending.empty()) return -EAGAIN;
    const std::size_t n = std::min(size, pending.size());
    std::memcpy(buffer, pending.data(), n);
    pending.erase(0, n);
    return static_cast<long>(n);
  }
  int wait_readable(int, int timeout_ms) noexcept override {
    if (!pending.empty() || read_error != 0) return 1;
    monotonic += std::int64_t{timeout_ms} * 1'000'000;  // waited the whole timeout
    return 0;
  }
  std::int64_t monotonic_ns() noexcept override { return monotonic; }
};

class StampSink final : public NmeaSentenceSink {
 public:
  void on_sentence(const Sentence&, std::chrono::nanoseconds at) noexcept override {
    ++sentences;
    last_at = at;
  }
  int sentences = 0;
  std::chrono::nanoseconds last_at{0};
};

std::string gga() {
  return test::with_checksum("GNGGA,123519.00,4807.038,N,01131.000,E,4,12,0.9,545.4,M,46.9,M,1.0,0001") + "\r\n";
}

SerialGpsConfig config(bool at_arrival) {
  SerialGpsConfig c;
  c.device_path = "/dev/gps-tractor";
  c.reconnect_initial_backoff = 100ms;
  c.reconnect_max_backoff = 400ms;
  c.stamp_at_arrival = at_arrival;
  return c;
}

TEST(SerialPortTest, OpensExclusiveRawWithoutSoftwareFlowControlAndFlushed) {
  ScriptedSerialCalls line;
  line.pending = "stale bytes from before the open";
  SerialPort port(line);
  ASSERT_EQ(port.open("/dev/gps-tractor", 115200), 0) << port.failed_step();
  EXPECT_EQ(line.exclusive_calls, 1);
  EXPECT_EQ(line.flushes, 1);
  EXPECT_TRUE(line.pending.empty());
  EXPECT_EQ(line.applied.c_iflag & (IXON | IXOFF | IXANY), 0u);
  EXPECT_EQ(line.applied.c_lflag & (ICANON | ECHO), 0u);
  EXPECT_EQ(::cfgetispeed(&line.applied), static_cast<speed_t>(B115200));
  EXPECT_EQ(line.applied.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
}

TEST(SerialPortTest, SettingsTheLineDidNotKeepAreRefused) {
  ScriptedSerialCalls line;
  line.drops_the_baud = true;
  SerialPort port(line);
  EXPECT_EQ(port.open("/dev/gps-tractor", 115200), EIO);
  EXPECT_STREQ(port.failed_step(), "tcsetattr read-back");
  EXPECT_FALSE(port.is_open());
  EXPECT_EQ(line.open_fds, 0);
}

TEST(SerialPortTest, ADirectoryIsRefusedNamingTheCall) {
  const auto dir = std::filesystem::temp_directory_path();
  SerialPort port;
  EXPECT_EQ(port.open(dir.c_str(), 115200), EISDIR);
  EXPECT_STREQ(port.failed_step(), "open");
}

TEST(SerialPortTest, ASecondOpenOfAnExclusiveLineIsRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: TIOCEXCL does not bind CAP_SYS_ADMIN";
  test::PseudoTerminal pty;
  SerialPort first;
  ASSERT_EQ(first.open(pty.slave_path().c_str(), 115200), 0);
  SerialPort second;
  EXPECT_EQ(second.open(pty.slave_path().c_str(), 115200), EBUSY);
}

TEST(SerialGpsReaderTest, SentenceIsStampedWhenItsBytesArriveNotAtThePoll) {
  ScriptedSerialCalls line;
  SerialGpsDriver driver(line);
  ASSERT_EQ(driver.configure(config(true)), SerialGpsConfigError::kNone);
  driver.read_once(0);  // opens
  ASSERT_TRUE(driver.connected());
  line.monotonic = 5'000'000'000;
  line.pending = gga();
  driver.read_once(0);
  StampSink sink;
  driver.poll(5'045ms, &sink);  // the next tick, 45 ms later
  ASSERT_EQ(sink.sentences, 1);
  EXPECT_EQ(sink.last_at, 5'000ms);
  ASSERT_TRUE(driver.fix().last_fix().has_value());
  EXPECT_EQ(driver.fix().last_fix()->received_at, 5'000ms);
}

TEST(SerialGpsReaderTest, EioClosesTheLineAndItIsReopenedAfterTheBackoff) {
  ScriptedSerialCalls line;
  SerialGpsDriver driver(line);
  ASSERT_EQ(driver.configure(config(true)), SerialGpsConfigError::kNone);
  driver.read_once(0);
  line.read_error = -EIO;  // the USB receiver was unplugged
  driver.read_once(0);
  StampSink sink;
  driver.poll(0ns, &sink);
  EXPECT_FALSE(driver.connected());
  EXPECT_EQ(driver.counters().read_errors, 1u);
  EXPECT_EQ(driver.counters().last_error_number, EIO);
  EXPECT_EQ(line.open_fds, 0);
  line.monotonic += 99'000'000;
  driver.read_once(0);
  EXPECT_FALSE(driver.connected());
  line.monotonic += 1'000'000;
  driver.read_once(0);
  EXPECT_TRUE(driver.connected());
  line.pending = gga();
  driver.read_once(0);
  driver.poll(0ns, &sink);
  EXPECT_EQ(sink.sentences, 1);
  EXPECT_EQ(driver.counters().connects, 2u);
}

TEST(SerialGpsReaderTest, LineThatStaysOpenButSilentIsReopenedAndComesBack) {
  ScriptedSerialCalls line;
  SerialGpsDriver driver(line);
  ASSERT_EQ(driver.configure(config(true)), SerialGpsConfigError::kNone);
  driver.read_once(0);
  for (int i = 0; i < 19; ++i) driver.read_once(100);  // 1.9 s of nothing
  EXPECT_TRUE(driver.connected());
  driver.read_once(100);  // 2 s
  StampSink sink;
  driver.poll(0ns, &sink);
  EXPECT_FALSE(driver.connected());
  EXPECT_EQ(driver.counters().silent_reopens, 1u);
  line.monotonic += 100'000'000;
  driver.read_once(0);
  EXPECT_TRUE(driver.connected());
  line.pending = gga();
  driver.read_once(0);
  driver.poll(0ns, &sink);
  EXPECT_EQ(sink.sentences, 1);
}

TEST(SerialGpsReaderTest, ReaderThreadDeliversAPseudoTerminalsSentences) {
  test::PseudoTerminal pty;
  SerialGpsDriver driver;
  auto c = config(true);
  c.device_path = pty.slave_path();
  ASSERT_EQ(driver.configure(c), SerialGpsConfigError::kNone);
  driver.start_reader();
  StampSink sink;
  for (int i = 0; i < 2000 && !driver.connected(); ++i) std::this_thread::sleep_for(1ms);
  ASSERT_TRUE(driver.connected());
  const auto written = std::chrono::nanoseconds(kernel_serial_calls().monotonic_ns());
  pty.write(gga());
  for (int i = 0; i < 2000 && sink.sentences == 0; ++i) {
    std::this_thread::sleep_for(1ms);
    driver.poll(0ns, &sink);
  }
  ASSERT_EQ(sink.sentences, 1);
  EXPECT_GE(sink.last_at, written);
  EXPECT_LT(sink.last_at - written, 1s);
}

TEST(SerialGpsDriverPolledTest, SilentLineIsReopenedInPolledModeToo) {
  ScriptedSerialCalls line;
  SerialGpsDriver driver(line);
  ASSERT_EQ(driver.configure(config(false)), SerialGpsConfigError::kNone);
  driver.poll(0ms, nullptr);
  ASSERT_TRUE(driver.connected());
  driver.poll(1'999ms, nullptr);
  EXPECT_TRUE(driver.connected());
  driver.poll(2'000ms, nullptr);
  EXPECT_FALSE(driver.connected());
  EXPECT_EQ(driver.counters().silent_reopens, 1u);
}

}  // namespace
}  // namespace hitch::gps
