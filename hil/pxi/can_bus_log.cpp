#include "hil/pxi/can_bus_log.hpp"

#include <cstring>

namespace hitch::hil::pxi {

bool CanBusLog::open(const std::string& path, can::CanTransport& listener, std::uint64_t unix_time_at_zero_s,
                     std::string& error) {
  if (!writer_.open(path, error)) return false;
  listener_ = &listener;
  unix_zero_s_ = unix_time_at_zero_s;
  frames_ = 0;
  failed_ = false;
  return true;
}

bool CanBusLog::drain() noexcept {
  if (listener_ == nullptr) return false;
  can::CanReceived received;
  for (int n = 0; n < 1024; ++n) {
    const can::CanIoStatus status = listener_->receive(received);
    if (status != can::CanIoStatus::kOk && status != can::CanIoStatus::kBusError) break;
    can::CandumpRecord record;
    const std::int64_t t_ns = received.timestamp_ns < 0 ? 0 : received.timestamp_ns;
    record.timestamp_s = unix_zero_s_ + static_cast<std::uint64_t>(t_ns / 1'000'000'000);
    record.timestamp_us = static_cast<std::uint32_t>((t_ns % 1'000'000'000) / 1000);
    std::memcpy(record.interface_name, "can0", 5);
    record.frame = received.frame;
    if (!writer_.write(record)) failed_ = true;
    ++frames_;
  }
  return !failed_;
}

bool CanBusLog::close() noexcept {
  const bool flushed = writer_.flush();
  writer_.close();
  listener_ = nullptr;
  return flushed && !failed_;
}

}  // namespace hitch::hil::pxi
