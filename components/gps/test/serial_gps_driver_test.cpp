#include "components/gps/serial_gps_driver.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "components/gps/test/nmea_test_support.hpp"
#include "components/gps/test/pseudo_terminal.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::gps {
namespace {

using namespace std::chrono_literals;
using test::PseudoTerminal;
using test::with_checksum;

// Keeps the GGA times it receives in storage reserved up front, so it never allocates.
class RecordingSink final : public NmeaSentenceSink {
 public:
  RecordingSink() { gga_seconds_of_day.reserve(4096); }
  void on_sentence(const Sentence& sentence, std::chrono::nanoseconds) noexcept override {
    ++sentences;
    if (const auto* gga = std::get_if<GgaData>(&sentence.data); gga != nullptr && gga->time) {
      gga_seconds_of_day.push_back(gga->time->hour * 3600 + gga->time->minute * 60 + gga->time->second);
    }
  }
  std::size_t sentences = 0;
  std::vector<int> gga_seconds_of_day;
};

std::string gga_at(int second_of_day) {
  char body[128];
  std::snprintf(body, sizeof body, "GNGGA,%02d%02d%02d.00,4134.50180205,N,09345.03586649,W,4,19,0.7,280.827,M,-31.442,M,5.8,0002",
                second_of_day / 3600, second_of_day / 60 % 60, second_of_day % 60);
  return with_checksum(body);
}

std::string flip_last_checksum_digit(std::string sentence) {
  sentence.back() = sentence.back() == '0' ? '1' : '0';
  return sentence;
}

SerialGpsConfig config_for(std::string path) {
  SerialGpsConfig config;
  config.device_path = std::move(path);
  config.baud = 115200;
  config.reconnect_initial_backoff = 100ms;
  config.reconnect_max_backoff = 400ms;
  return config;
}

// Polls until `done` or a wall-clock limit (the pty hands bytes over asynchronously).
template <typename Done>
void poll_until(SerialGpsDriver& driver, std::chrono::nanoseconds& now, NmeaSentenceSink* sink, Done done) {
  for (int i = 0; i < 2000 && !done(); ++i) {
    now += 1ms;
    driver.poll(now, sink);
    if (!done()) std::this_thread::sleep_for(1ms);
  }
}

TEST(SerialGpsDriverTest, ConfigureRefusesUnsupportedBaudAndEmptyPath) {
  SerialGpsDriver driver;
  auto config = config_for("/dev/null");
  config.baud = 4800;
  EXPECT_EQ(driver.configure(config), SerialGpsConfigError::kUnsupportedBaud);
  config.baud = 921600;
  config.device_path.clear();
  EXPECT_EQ(driver.configure(config), SerialGpsConfigError::kEmptyDevicePath);
  config = config_for("/dev/null");
  config.reconnect_max_backoff = 10ms;
  EXPECT_EQ(driver.configure(config), SerialGpsConfigError::kBadBackoff);
  for (const int baud : {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600}) {
    config = config_for("/dev/null");
    config.baud = baud;
    EXPECT_EQ(driver.configure(config), SerialGpsConfigError::kNone) << baud;
  }
}

TEST(SerialGpsDriverTest, MissingDeviceRetriesWithDoublingBackoff) {
  SerialGpsDriver driver;
  ASSERT_EQ(driver.configure(config_for("/nonexistent/hitch-gps")), SerialGpsConfigError::kNone);
  driver.poll(0ms, nullptr);
  EXPECT_EQ(driver.counters().open_failures, 1U);
  EXPECT_EQ(driver.counters().last_error_number, ENOENT);
  EXPECT_EQ(driver.next_connect_attempt(), 100ms);
  driver.poll(99ms, nullptr);  // not yet due
  EXPECT_EQ(driver.counters().open_failures, 1U);
  driver.poll(100ms, nullptr);
  EXPECT_EQ(driver.next_connect_attempt(), 300ms);
  driver.poll(300ms, nullptr);
  EXPECT_EQ(driver.next_connect_attempt(), 700ms);
  driver.poll(700ms, nullptr);
  EXPECT_EQ(driver.next_connect_attempt(), 1100ms);  // capped at 400 ms
  EXPECT_EQ(driver.counters().open_failures, 4U);
  EXPECT_FALSE(driver.connected());
}

TEST(SerialGpsDriverTest, DeliversEveryGoodSentenceOnceAndCountsEveryBadOne) {
  PseudoTerminal pty;
  SerialGpsDriver driver;
  ASSERT_EQ(driver.configure(config_for(pty.slave_path())), SerialGpsConfigError::kNone);
  std::chrono::nanoseconds now{0};
  driver.poll(now, nullptr);
  ASSERT_TRUE(driver.connected());

  std::mt19937 rng(5);
  std::uniform_int_distribution<int> garbage_length(0, 12);
  std::uniform_int_distribution<int> garbage_byte(0, 255);
  std::uniform_int_distribution<int> kind(0, 9);
  std::string stream;
  std::vector<int> expected_gga_seconds;
  std::array<std::uint64_t, kNmeaStatusCount> expected_rejected{};
  std::uint64_t expected_garbage = 0;
  bool line_left_open = false;  // after a cut-off sentence, the garbage joins that line
  for (int i = 0; i < 400; ++i) {
    for (int g = garbage_length(rng); g > 0; --g) {
      const char byte = static_cast<char>(garbage_byte(rng));
      if (byte == '$' || byte == '!' || byte == '\r' || byte == '\n') continue;  // those would frame a line
      stream += byte;
      if (!line_left_open) ++expected_garbage;
    }
    line_left_open = false;
    const std::string terminator = rng() % 2 == 0 ? "\r\n" : "\n";
    const int second = 40000 + i;
    switch (kind(rng)) {
      case 0:
        stream += flip_last_checksum_digit(gga_at(second)) + terminator;
        ++expected_rejected[static_cast<std::size_t>(NmeaStatus::kBadChecksum)];
        break;
      case 1:
        stream += gga_at(second).substr(0, gga_at(second).size() - 3) + terminator;
        ++expected_rejected[static_cast<std::size_t>(NmeaStatus::kMissingChecksum)];
        break;
      case 2:
        stream += "$GPTXT,01,01,02,ANTSTATUS=OK*3B" + terminator;
        ++expected_rejected[static_cast<std::size_t>(NmeaStatus::kUnknownSentence)];
        break;
      case 3:
        stream.append(1, '$').append(300, 'A').append(terminator);
        ++expected_rejected[static_cast<std::size_t>(NmeaStatus::kTooLong)];
        break;
      case 4:
        stream += gga_at(second).substr(0, 30);  // cut off by the next sentence's '$'
        line_left_open = true;
        ++expected_rejected[static_cast<std::size_t>(NmeaStatus::kTruncated)];
        break;
      case 5:
        stream += "$GPHDT,27\xB0" "4.07,T*03" + terminator;
        ++expected_rejected[static_cast<std::size_t>(NmeaStatus::kNonAscii)];
        break;
      default:
        stream += gga_at(second) + terminator;
        expected_gga_seconds.push_back(second);
        break;
    }
  }
  stream += gga_at(50000) + "\r\n";
  expected_gga_seconds.push_back(50000);

  RecordingSink sink;
  std::uniform_int_distribution<std::size_t> chunk_length(1, 64);
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t length = std::min(chunk_length(rng), stream.size() - at);
    pty.write(std::string_view(stream).substr(at, length));
    at += length;
    now += 1ms;
    driver.poll(now, &sink);
  }
  poll_until(driver, now, &sink, [&] { return sink.gga_seconds_of_day.size() >= expected_gga_seconds.size(); });

  EXPECT_EQ(sink.gga_seconds_of_day, expected_gga_seconds);
  EXPECT_EQ(driver.counters().accepted, expected_gga_seconds.size());
  EXPECT_EQ(driver.counters().rejected, expected_rejected);
  EXPECT_EQ(driver.counters().garbage_bytes, expected_garbage);
  EXPECT_EQ(driver.counters().connects, 1U);
  EXPECT_TRUE(driver.connected());
  ASSERT_TRUE(driver.fix().last_fix().has_value());
  EXPECT_EQ(driver.fix().last_fix()->quality, FixQuality::kRtkFixed);
}

TEST(SerialGpsDriverTest, PollingAllocatesNothing) {
  PseudoTerminal pty;
  SerialGpsDriver driver;
  ASSERT_EQ(driver.configure(config_for(pty.slave_path())), SerialGpsConfigError::kNone);
  std::chrono::nanoseconds now{0};
  driver.poll(now, nullptr);
  ASSERT_TRUE(driver.connected());
  std::string stream;
  for (int i = 0; i < 50; ++i) stream += gga_at(i) + "\r\n$GPHDT,274.07,T*04\r\n";
  pty.write(stream);
  RecordingSink sink;
  {
    const testing::AllocationCounter counter;
    poll_until(driver, now, &sink, [&] { return sink.gga_seconds_of_day.size() >= 50; });
    EXPECT_EQ(counter.allocations(), 0U);
  }
  EXPECT_EQ(sink.gga_seconds_of_day.size(), 50U);
  EXPECT_EQ(driver.counters().rejected_for(NmeaStatus::kBadChecksum), 50U);
}

TEST(SerialGpsDriverTest, ReconnectsWithBackoffAfterTheOtherEndCloses) {
  // The driver opens a udev-style symlink; the "receiver" is unplugged (master closed, link
  // removed) and plugged in again as a new pseudo-terminal behind the same link.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hitch-gps-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path link = dir / "gps0";
  std::filesystem::remove(link);

  auto first = std::make_unique<PseudoTerminal>();
  std::filesystem::create_symlink(first->slave_path(), link);
  SerialGpsDriver driver;
  ASSERT_EQ(driver.configure(config_for(link.string())), SerialGpsConfigError::kNone);
  RecordingSink sink;
  std::chrono::nanoseconds now{0};
  driver.poll(now, &sink);
  ASSERT_TRUE(driver.connected());
  first->write(gga_at(100) + "\r\n$GNGGA,1234");  // the second sentence is cut by the unplug
  poll_until(driver, now, &sink, [&] { return sink.sentences == 1; });
  ASSERT_EQ(sink.sentences, 1U);

  first->close_master();
  std::filesystem::remove(link);
  poll_until(driver, now, &sink, [&] { return !driver.connected(); });
  ASSERT_FALSE(driver.connected());
  EXPECT_EQ(driver.counters().end_of_file + driver.counters().read_errors, 1U);
  EXPECT_EQ(driver.counters().rejected_for(NmeaStatus::kTruncated), 1U);  // the partial line, counted
  const std::chrono::nanoseconds disconnected_at = now;
  EXPECT_EQ(driver.next_connect_attempt(), disconnected_at + 100ms);

  driver.poll(disconnected_at + 100ms, &sink);  // device still absent
  EXPECT_EQ(driver.counters().open_failures, 1U);
  EXPECT_EQ(driver.next_connect_attempt(), disconnected_at + 300ms);

  PseudoTerminal second;
  std::filesystem::create_symlink(second.slave_path(), link);
  driver.poll(disconnected_at + 299ms, &sink);
  EXPECT_FALSE(driver.connected());
  now = disconnected_at + 300ms;
  driver.poll(now, &sink);
  ASSERT_TRUE(driver.connected());
  EXPECT_EQ(driver.counters().connects, 2U);
  second.write(gga_at(101) + "\r\n");
  poll_until(driver, now, &sink, [&] { return sink.sentences == 2; });
  EXPECT_EQ(sink.gga_seconds_of_day, (std::vector<int>{100, 101}));

  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hitch::gps
