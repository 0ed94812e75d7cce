#pragma once
// The bus-off recovery of a CAN controller as ISO 11898-1 prescribes, seen from its driver and
// fed by the error reports of any backend (SocketCAN error frames; the userspace buses emit the
// same). A controller whose transmit error counter passes 255 is bus-off; once restarted (the
// kernel's restart-ms timer, `ip link set can0 type can restart`, or a down/up) it may transmit
// again only after it has seen 128 occurrences of 11 consecutive recessive bits, 128 x 11 bit
// times at the least (2.816 ms at 500 kbit/s), with its error counters reset. Restarts are
// counted in a sliding window: past the budget the driver gives up and stays silent until the
// controller is error-active and the window holds no restart, so a bus that keeps failing is a
// stop for the supervisor, not an endless flapping of commands.
//
//   error-active --passive--> error-passive --bus-off--> bus-off --restart--> recovering
//        ^                                                                       |
//        +------------------- 128 x 11 bit times after the restart --------------+
//
// Pure and clocked by its caller (simulated time in tests and lockstep); never allocates.
#include <array>
#include <cstdint>
#include <string>

#include "framework/can/can_error_frame.hpp"

namespace hitch::can {

enum class CanControllerState : std::uint8_t { kErrorActive, kErrorPassive, kBusOff, kRecovering };
const char* to_string(CanControllerState state) noexcept;

inline constexpr std::uint32_t kMaxRestartBudget = 32;

struct CanRecoveryConfig {
  std::uint32_t bit_rate_bps = 500'000;    // the bus's rate (the DBC's Baudrate)
  std::uint32_t max_restarts = 10;         // restarts within window_ns; the next bus-off gives up
  std::int64_t window_ns = 1'000'000'000;
};

// Empty when usable, else what is wrong ("bit_rate_bps must be 10000..1000000").
std::string validate(const CanRecoveryConfig& config);

// 128 x 11 bit times at the bit rate, rounded up to the nanosecond.
std::int64_t iso_recovery_ns(std::uint32_t bit_rate_bps) noexcept;

struct CanRecoveryStatus {
  CanControllerState state = CanControllerState::kErrorActive;
  bool gave_up = false;                  // the restart budget is spent: the driver stays silent
  std::uint32_t restarts_in_window = 0;  // restarts within the last window
  std::uint64_t bus_offs = 0;            // bus-off reports (every retry that failed included)
  std::uint64_t restarts = 0;
  std::uint64_t recoveries = 0;          // recovery waits completed (back to error-active)
  std::uint64_t give_ups = 0;
  std::int64_t outage_since_ns = -1;     // the first bus-off of the outage in progress; -1: none
  std::int64_t recovery_done_ns = -1;    // while recovering: when the controller may transmit
  std::uint8_t tx_error_count = 0;       // the newest counters a report carried (CAN_ERR_CNT)
  std::uint8_t rx_error_count = 0;
};

class CanBusOffRecovery {
 public:
  explicit CanBusOffRecovery(const CanRecoveryConfig& config = {}) noexcept;

  // One decoded error report, received at at_ns.
  void on_report(const CanErrorReport& report, std::int64_t at_ns) noexcept;
  // The backend left bus-off without a restart report (SocketCAN's probe found the carrier
  // back after a down/up): the same as a restart at at_ns.
  void on_restart(std::int64_t at_ns) noexcept;
  // Ends a recovery wait that is over, drains the restart window, lifts a give-up.
  void advance(std::int64_t now_ns) noexcept;

  // The driver may hand the controller a frame: not bus-off, not recovering, not given up.
  bool may_transmit() const noexcept;
  const CanRecoveryStatus& status() const noexcept { return status_; }
  const CanRecoveryConfig& config() const noexcept { return config_; }

 private:
  void restart(std::int64_t at_ns) noexcept;
  std::uint32_t count_in_window(std::int64_t now_ns) const noexcept;

  CanRecoveryConfig config_;
  std::int64_t wait_ns_;
  CanRecoveryStatus status_{};
  std::array<std::int64_t, kMaxRestartBudget + 1> restart_ns_{};  // ring of the newest restarts
  std::uint32_t ring_next_ = 0;
  std::uint32_t ring_count_ = 0;
};

}  // namespace hitch::can
