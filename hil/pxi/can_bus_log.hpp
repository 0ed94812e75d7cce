#pragma once
// The run's can.log: a listening node on the bus (as candump is) writes every frame and error
// frame it receives in candump -L format (framework/can/candump_log), stamped with the bus's
// time plus the Unix time of simulated zero. Buffered stdio: no allocation per frame.
#include <cstdint>
#include <string>

#include "framework/can/candump_log.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::hil::pxi {

class CanBusLog {
 public:
  // unix_time_at_zero_s: the wall-clock second that simulated time 0 stands for.
  bool open(const std::string& path, can::CanTransport& listener, std::uint64_t unix_time_at_zero_s, std::string& error);

  // Writes every frame received since the last call; returns false once a write failed.
  bool drain() noexcept;
  bool close() noexcept;

  std::uint64_t frames_logged() const noexcept { return frames_; }

 private:
  can::CanTransport* listener_ = nullptr;
  can::CandumpWriter writer_;
  std::uint64_t unix_zero_s_ = 0;
  std::uint64_t frames_ = 0;
  bool failed_ = false;
};

}  // namespace hitch::hil::pxi
