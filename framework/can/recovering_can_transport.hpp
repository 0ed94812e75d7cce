#pragma once
// The vehicle's CAN driver layer over any backend: every error report the backend receives
// feeds the bus-off recovery (can_bus_off_recovery.hpp), and sends are refused while the
// controller is bus-off, inside its ISO 11898 recovery wait (128 x 11 bit times after the
// restart) or given up after its restart budget, so commands never queue in a controller that
// cannot send them and go out stale when it can. The state and counters are on link_status(),
// where the CAN input component reads them for the supervisor.
//
// The restart itself is the backend's: on the vehicle the kernel's restart-ms timer
// (docs/can.md), against the HIL the emulated controller's. Clocked by on_tick (the poller's
// now) and the receive stamps, both on the backend's clock. Never allocates, never blocks.
#include "framework/can/can_bus_off_recovery.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::can {

struct RecoveringCanCounts {
  std::uint64_t refused_recovering = 0;  // sends refused during bus-off or the recovery wait
  std::uint64_t refused_given_up = 0;    // sends refused after the restart budget was spent
};

class RecoveringCanTransport final : public CanTransport {
 public:
  // inner outlives this; config must pass validate().
  RecoveringCanTransport(CanTransport& inner, const CanRecoveryConfig& config) noexcept
      : inner_(&inner), recovery_(config) {}

  CanIoStatus send(const can_frame& frame) noexcept override;
  CanIoStatus receive(CanReceived& out) noexcept override;
  // Bus-off while the controller may not transmit (bus-off or recovering); else the backend's.
  CanBusState bus_state() const noexcept override;
  CanLinkStatus link_status() const noexcept override;
  bool timestamps_are_monotonic() const noexcept override { return inner_->timestamps_are_monotonic(); }
  void on_tick(std::int64_t now_ns) noexcept override;

  const CanBusOffRecovery& recovery() const noexcept { return recovery_; }
  const RecoveringCanCounts& counts() const noexcept { return counts_; }

 private:
  void advance_to(std::int64_t now_ns) noexcept;

  CanTransport* inner_;
  CanBusOffRecovery recovery_;
  RecoveringCanCounts counts_{};
  std::int64_t now_ns_ = 0;
  std::uint32_t refused_streak_ = 0;
};

}  // namespace hitch::can
