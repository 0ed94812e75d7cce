#pragma once
// A CAN controller's bus-off as the userspace buses emulate it for a node, reported through
// the error frames a SocketCAN controller gives (<linux/can/error.h>), so the node's driver
// cannot tell it from a real one. A disturbance of the node's transmissions (a failing
// transceiver, a short on its stub) makes every frame it sends fail: its transmit error
// counter passes 96 (warning), 128 (passive) and 255 (bus-off) within the automatic
// retransmissions of one frame. Bus-off, it neither sends, receives nor acknowledges. After
// restart_ns the kernel's restart-ms timer restarts it (CAN_ERR_RESTARTED); it then waits 128 x
// 11 recessive bit times (ISO 11898-1) before it is back on the bus, and if the disturbance is
// still there its first frame fails again: bus-off again, a retry the driver counts.
//
// Pure and clocked by its caller (the HIL's bus time); never allocates.
#include <linux/can.h>

#include <array>
#include <cstdint>

namespace hitch::can {

struct EmulatedBusOffConfig {
  std::uint32_t bit_rate_bps = 500'000;  // the DBC's Baudrate
  std::int64_t restart_ns = 20'000'000;  // the interface's restart-ms (docs/can.md)
};

class EmulatedBusOff {
 public:
  EmulatedBusOff() noexcept : EmulatedBusOff(EmulatedBusOffConfig{}) {}
  explicit EmulatedBusOff(const EmulatedBusOffConfig& config) noexcept;

  // The node's transmissions fail from now_ns for duration_ns (a later one extends it).
  void disturb(std::int64_t now_ns, std::int64_t duration_ns) noexcept;
  // Runs the controller up to now_ns; the error frames it reports meanwhile are queued.
  void advance(std::int64_t now_ns) noexcept;
  // The oldest queued report and its time; false when none.
  bool pop_report(can_frame& frame, std::int64_t& at_ns) noexcept;

  // Takes part in the bus: sends, receives and acknowledges frames.
  bool on_bus() const noexcept { return phase_ == Phase::kOnBus; }
  std::uint64_t bus_offs() const noexcept { return bus_offs_; }
  std::uint64_t restarts() const noexcept { return restarts_; }
  std::uint64_t lost_reports() const noexcept { return lost_reports_; }

 private:
  enum class Phase : std::uint8_t { kOnBus, kBusOff, kRecovering };
  struct Report {
    can_frame frame{};
    std::int64_t at_ns = 0;
  };
  void go_bus_off(std::int64_t at_ns) noexcept;
  void queue(const can_frame& frame, std::int64_t at_ns) noexcept;

  EmulatedBusOffConfig config_;
  std::int64_t wait_ns_;
  Phase phase_ = Phase::kOnBus;
  std::int64_t next_ns_ = 0;          // the restart (bus-off) or the wait's end (recovering)
  std::int64_t disturbed_until_ns_ = 0;
  std::array<Report, 16> reports_{};  // a ring; a full one drops the oldest (counted)
  std::uint32_t head_ = 0;
  std::uint32_t count_ = 0;
  std::uint64_t bus_offs_ = 0;
  std::uint64_t restarts_ = 0;
  std::uint64_t lost_reports_ = 0;
};

}  // namespace hitch::can
