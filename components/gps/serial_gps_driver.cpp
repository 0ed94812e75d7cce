#include "components/gps/serial_gps_driver.hpp"

#include <algorithm>
#include <cstring>
#include <span>
#include <utility>

#include "components/gps/nmea_parser.hpp"

namespace hitch::gps {

std::string_view describe(SerialGpsConfigError error) noexcept {
  switch (error) {
    case SerialGpsConfigError::kNone: return "ok";
    case SerialGpsConfigError::kEmptyDevicePath: return "device_path is empty";
    case SerialGpsConfigError::kUnsupportedBaud: return "baud is not one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600";
    case SerialGpsConfigError::kBadBackoff: return "reconnect backoff must satisfy 0 < initial <= max";
    case SerialGpsConfigError::kZeroReadBudget: return "max_bytes_per_poll must be positive";
    case SerialGpsConfigError::kBadSilenceTimeout: return "silence_timeout must not be negative";
  }
  return "unknown configuration error";
}

std::uint64_t SerialGpsCounters::rejected_total() const noexcept {
  std::uint64_t total = 0;
  for (const std::uint64_t count : rejected) total += count;
  return total;
}

SerialGpsDriver::SerialGpsDriver(SerialCalls& calls) noexcept : port_(calls) {}

SerialGpsDriver::~SerialGpsDriver() { stop_reader(); }

void SerialGpsDriver::stop_reader() noexcept {
  if (!reader_thread_.joinable()) return;
  stop_.store(true, std::memory_order_relaxed);
  reader_thread_.join();
  stop_.store(false, std::memory_order_relaxed);
}

SerialGpsConfigError SerialGpsDriver::configure(SerialGpsConfig config) {
  if (config.device_path.empty()) return SerialGpsConfigError::kEmptyDevicePath;
  if (!is_supported_baud(config.baud)) return SerialGpsConfigError::kUnsupportedBaud;
  if (config.reconnect_initial_backoff <= std::chrono::nanoseconds::zero() ||
      config.reconnect_max_backoff < config.reconnect_initial_backoff) {
    return SerialGpsConfigError::kBadBackoff;
  }
  if (config.max_bytes_per_poll == 0) return SerialGpsConfigError::kZeroReadBudget;
  if (config.silence_timeout < std::chrono::nanoseconds::zero()) return SerialGpsConfigError::kBadSilenceTimeout;
  stop_reader();
  port_.close();
  config_ = std::move(config);
  backoff_ = config_.reconnect_initial_backoff;
  next_connect_attempt_ = std::chrono::nanoseconds::min();
  reader_.connected.store(false);
  lines_.reset();
  if (config_.stamp_at_arrival) {
    // 256 lines: 2.5 s of a 20 Hz GGA+RMC+GST stream, far more than one tick can leave behind.
    lines_ = std::make_unique<rt::SpscQueue<StampedLine>>(256);
  }
  return SerialGpsConfigError::kNone;
}

void SerialGpsDriver::start_reader() {
  if (!lines_ || reader_thread_.joinable()) return;
  reader_thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_relaxed)) read_once(100);
    port_.close();
    reader_.connected.store(false);
  });
}

bool SerialGpsDriver::connected() const noexcept {
  return lines_ ? reader_.connected.load(std::memory_order_relaxed) : port_.is_open();
}

void SerialGpsDriver::poll(std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept {
  if (config_.device_path.empty()) return;  // not configured
  if (lines_) {
    take_stamped_lines(sink);
  } else {
    poll_port(now, sink);
  }
}

void SerialGpsDriver::take_stamped_lines(NmeaSentenceSink* sink) noexcept {
  StampedLine line;
  while (lines_->try_pop(line)) {
    const FramedLine framed{line.kind, std::string_view(line.text.data(), line.length)};
    on_line(framed, std::chrono::nanoseconds(line.at_ns), sink);
  }
  counters_.garbage_bytes = reader_.garbage_bytes.load(std::memory_order_relaxed);
  counters_.connects = reader_.connects.load(std::memory_order_relaxed);
  counters_.open_failures = reader_.open_failures.load(std::memory_order_relaxed);
  counters_.end_of_file = reader_.end_of_file.load(std::memory_order_relaxed);
  counters_.read_errors = reader_.read_errors.load(std::memory_order_relaxed);
  counters_.silent_reopens = reader_.silent_reopens.load(std::memory_order_relaxed);
  counters_.lines_dropped = reader_.lines_dropped.load(std::memory_order_relaxed);
  counters_.last_error_number = reader_.last_error_number.load(std::memory_order_relaxed);
  counters_.last_failed_step = reader_.last_failed_step.load(std::memory_order_relaxed);
}

void SerialGpsDriver::push_line(FramedLineKind kind, std::string_view text, std::int64_t at_ns) noexcept {
  StampedLine line;
  line.kind = kind;
  line.length = static_cast<std::uint8_t>(std::min(text.size(), line.text.size()));
  std::memcpy(line.text.data(), text.data(), line.length);
  line.at_ns = at_ns;
  if (!lines_->try_push(line)) reader_.lines_dropped.fetch_add(1, std::memory_order_relaxed);
}

void SerialGpsDriver::reader_disconnect(std::chrono::nanoseconds now) noexcept {
  port_.close();
  reader_.connected.store(false, std::memory_order_relaxed);
  if (framer_.abandon_partial_line()) push_line(FramedLineKind::kInterrupted, {}, now.count());
  schedule_reconnect(now);
}

void SerialGpsDriver::read_once(int wait_ms) noexcept {
  SerialCalls& calls = port_.calls();
  std::chrono::nanoseconds now(calls.monotonic_ns());
  if (!port_.is_open()) {
    if (now < next_connect_attempt_) {
      if (wait_ms > 0) {
        const auto wait = std::min(next_connect_attempt_ - now, std::chrono::nanoseconds(std::chrono::milliseconds(wait_ms)));
        std::this_thread::sleep_for(wait);
      }
      return;
    }
    const int error = port_.open(config_.device_path.c_str(), config_.baud);
    if (error != 0) {
      reader_.open_failures.fetch_add(1, std::memory_order_relaxed);
      reader_.last_error_number.store(error, std::memory_order_relaxed);
      reader_.last_failed_step.store(port_.failed_step(), std::memory_order_relaxed);
      schedule_reconnect(now);
      return;
    }
    reader_.connects.fetch_add(1, std::memory_order_relaxed);
    reader_.connected.store(true, std::memory_order_relaxed);
    last_bytes_at_ = now;
  }
  const int ready = port_.wait_readable(wait_ms);
  now = std::chrono::nanoseconds(calls.monotonic_ns());
  if (ready < 0) {
    reader_.read_errors.fetch_add(1, std::memory_order_relaxed);
    reader_.last_error_number.store(-ready, std::memory_order_relaxed);
    reader_disconnect(now);
    return;
  }
  if (ready > 0) {
    for (std::size_t budget = config_.max_bytes_per_poll; budget > 0;) {
      const SerialReadResult result = port_.read_some(std::span(read_buffer_.data(), std::min(budget, read_buffer_.size())));
      // The moment the read returned is the bytes' arrival as userspace can know it.
      const std::int64_t at = calls.monotonic_ns();
      if (result.kind == SerialReadResult::Kind::kWouldBlock) break;
      if (result.kind == SerialReadResult::Kind::kEndOfFile || result.kind == SerialReadResult::Kind::kError) {
        if (result.kind == SerialReadResult::Kind::kEndOfFile) {
          reader_.end_of_file.fetch_add(1, std::memory_order_relaxed);
        } else {
          reader_.read_errors.fetch_add(1, std::memory_order_relaxed);
          reader_.last_error_number.store(result.error_number, std::memory_order_relaxed);
        }
        reader_disconnect(std::chrono::nanoseconds(at));
        return;
      }
      budget -= result.bytes;
      last_bytes_at_ = std::chrono::nanoseconds(at);
      framer_.feed(std::span<const std::uint8_t>(read_buffer_.data(), result.bytes),
                   [&](const FramedLine& line) {
                     if (line.kind == FramedLineKind::kComplete) backoff_ = config_.reconnect_initial_backoff;
                     push_line(line.kind, line.text, at);
                   });
      reader_.garbage_bytes.store(framer_.garbage_bytes(), std::memory_order_relaxed);
    }
  }
  if (config_.silence_timeout > std::chrono::nanoseconds::zero() && now - last_bytes_at_ >= config_.silence_timeout) {
    reader_.silent_reopens.fetch_add(1, std::memory_order_relaxed);
    reader_disconnect(now);
  }
}

void SerialGpsDriver::poll_port(std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept {
  if (!port_.is_open()) {
    if (now < next_connect_attempt_) return;
    const int error = port_.open(config_.device_path.c_str(), config_.baud);
    if (error != 0) {
      ++counters_.open_failures;
      counters_.last_error_number = error;
      counters_.last_failed_step = port_.failed_step();
      schedule_reconnect(now);
      return;
    }
    ++counters_.connects;
    last_bytes_at_ = now;
  }
  std::size_t budget = config_.max_bytes_per_poll;
  while (budget > 0) {
    const std::size_t chunk = std::min(budget, read_buffer_.size());
    const SerialReadResult result = port_.read_some(std::span(read_buffer_.data(), chunk));
    switch (result.kind) {
      case SerialReadResult::Kind::kData:
        budget -= result.bytes;
        last_bytes_at_ = now;
        framer_.feed(std::span<const std::uint8_t>(read_buffer_.data(), result.bytes),
                     [&](const FramedLine& line) { on_line(line, now, sink); });
        counters_.garbage_bytes = framer_.garbage_bytes();
        break;
      case SerialReadResult::Kind::kWouldBlock:
        budget = 0;
        break;
      case SerialReadResult::Kind::kEndOfFile:
        ++counters_.end_of_file;
        disconnect(now);
        return;
      case SerialReadResult::Kind::kError:
        ++counters_.read_errors;
        counters_.last_error_number = result.error_number;
        disconnect(now);
        return;
    }
  }
  if (config_.silence_timeout > std::chrono::nanoseconds::zero() && now - last_bytes_at_ >= config_.silence_timeout) {
    ++counters_.silent_reopens;
    disconnect(now);
  }
}

void SerialGpsDriver::on_line(const FramedLine& line, std::chrono::nanoseconds at, NmeaSentenceSink* sink) noexcept {
  NmeaStatus status = NmeaStatus::kOk;
  switch (line.kind) {
    case FramedLineKind::kOverlong:
      status = NmeaStatus::kTooLong;
      break;
    case FramedLineKind::kInterrupted:
      status = NmeaStatus::kTruncated;
      break;
    case FramedLineKind::kComplete:
      status = parse_nmea_sentence(line.text, sentence_).status;
      break;
  }
  if (status == NmeaStatus::kEncapsulated) {
    ++counters_.encapsulated;
    return;
  }
  if (status != NmeaStatus::kOk) {
    ++counters_.rejected[static_cast<std::size_t>(status)];
    return;
  }
  ++counters_.accepted;
  for (std::size_t i = 0; i < kNmeaWarningCount; ++i) {
    if (sentence_.warnings.has(static_cast<NmeaWarning>(i))) ++counters_.warnings[i];
  }
  if (!lines_) backoff_ = config_.reconnect_initial_backoff;  // the link works again: next outage starts small
  fix_.update(sentence_, at);
  if (sink != nullptr) sink->on_sentence(sentence_, at);
}

void SerialGpsDriver::disconnect(std::chrono::nanoseconds now) noexcept {
  port_.close();
  if (framer_.abandon_partial_line()) ++counters_.rejected[static_cast<std::size_t>(NmeaStatus::kTruncated)];
  schedule_reconnect(now);
}

void SerialGpsDriver::schedule_reconnect(std::chrono::nanoseconds now) noexcept {
  next_connect_attempt_ = now + backoff_;
  backoff_ = std::min(backoff_ * 2, config_.reconnect_max_backoff);
}

}  // namespace hitch::gps
