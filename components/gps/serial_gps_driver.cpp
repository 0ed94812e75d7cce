#include "components/gps/serial_gps_driver.hpp"

#include <algorithm>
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
  }
  return "unknown configuration error";
}

std::uint64_t SerialGpsCounters::rejected_total() const noexcept {
  std::uint64_t total = 0;
  for (const std::uint64_t count : rejected) total += count;
  return total;
}

SerialGpsConfigError SerialGpsDriver::configure(SerialGpsConfig config) {
  if (config.device_path.empty()) return SerialGpsConfigError::kEmptyDevicePath;
  if (!is_supported_baud(config.baud)) return SerialGpsConfigError::kUnsupportedBaud;
  if (config.reconnect_initial_backoff <= std::chrono::nanoseconds::zero() ||
      config.reconnect_max_backoff < config.reconnect_initial_backoff) {
    return SerialGpsConfigError::kBadBackoff;
  }
  if (config.max_bytes_per_poll == 0) return SerialGpsConfigError::kZeroReadBudget;
  port_.close();
  config_ = std::move(config);
  backoff_ = config_.reconnect_initial_backoff;
  next_connect_attempt_ = std::chrono::nanoseconds::min();
  return SerialGpsConfigError::kNone;
}

void SerialGpsDriver::poll(std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept {
  if (config_.device_path.empty()) return;  // not configured
  if (!port_.is_open()) {
    if (now < next_connect_attempt_) return;
    const int error = port_.open(config_.device_path.c_str(), config_.baud);
    if (error != 0) {
      ++counters_.open_failures;
      counters_.last_error_number = error;
      schedule_reconnect(now);
      return;
    }
    ++counters_.connects;
  }
  std::size_t budget = config_.max_bytes_per_poll;
  while (budget > 0) {
    const std::size_t chunk = std::min(budget, read_buffer_.size());
    const SerialReadResult result = port_.read_some(std::span(read_buffer_.data(), chunk));
    switch (result.kind) {
      case SerialReadResult::Kind::kData:
        budget -= result.bytes;
        framer_.feed(std::span<const std::uint8_t>(read_buffer_.data(), result.bytes),
                     [&](const FramedLine& line) { on_line(line, now, sink); });
        counters_.garbage_bytes = framer_.garbage_bytes();
        break;
      case SerialReadResult::Kind::kWouldBlock:
        return;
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
}

void SerialGpsDriver::on_line(const FramedLine& line, std::chrono::nanoseconds now, NmeaSentenceSink* sink) noexcept {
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
  backoff_ = config_.reconnect_initial_backoff;  // the link works again: next outage starts small
  fix_.update(sentence_, now);
  if (sink != nullptr) sink->on_sentence(sentence_, now);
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
