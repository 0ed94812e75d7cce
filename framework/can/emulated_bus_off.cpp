#include "framework/can/emulated_bus_off.hpp"

#include <linux/can/error.h>

#include "framework/can/can_bus_off_recovery.hpp"
#include "framework/can/can_frame_compat.hpp"

namespace hitch::can {
namespace {

// The kernel's error frame for a controller state change (can_change_state): the worse of tx
// and rx in data[1], the counters in data[6..7] (CAN_ERR_CNT).
can_frame state_frame(canid_t classes, std::uint8_t crtl, std::uint8_t tx_errors) noexcept {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | classes | CAN_ERR_CNT;
  set_frame_length(frame, CAN_ERR_DLC);
  frame.data[1] = crtl;
  frame.data[6] = tx_errors;
  return frame;
}

}  // namespace

EmulatedBusOff::EmulatedBusOff(const EmulatedBusOffConfig& config) noexcept
    : config_(config), wait_ns_(iso_recovery_ns(config.bit_rate_bps)) {}

void EmulatedBusOff::queue(const can_frame& frame, std::int64_t at_ns) noexcept {
  if (count_ == reports_.size()) {
    head_ = (head_ + 1) % reports_.size();
    --count_;
    ++lost_reports_;
  }
  reports_[(head_ + count_) % reports_.size()] = Report{frame, at_ns};
  ++count_;
}

bool EmulatedBusOff::pop_report(can_frame& frame, std::int64_t& at_ns) noexcept {
  if (count_ == 0) return false;
  frame = reports_[head_].frame;
  at_ns = reports_[head_].at_ns;
  head_ = (head_ + 1) % reports_.size();
  --count_;
  return true;
}

void EmulatedBusOff::go_bus_off(std::int64_t at_ns) noexcept {
  // Each failed frame adds 8 to the transmit error counter and is retransmitted at once: the
  // three levels pass within about a millisecond, reported at one time here.
  queue(state_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, 96), at_ns);
  queue(state_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 128), at_ns);
  queue(state_frame(CAN_ERR_BUSOFF, 0, 255), at_ns);
  phase_ = Phase::kBusOff;
  next_ns_ = at_ns + config_.restart_ns;
  ++bus_offs_;
}

void EmulatedBusOff::disturb(std::int64_t now_ns, std::int64_t duration_ns) noexcept {
  advance(now_ns);
  const std::int64_t until = duration_ns < 0 ? now_ns : now_ns + duration_ns;
  if (until > disturbed_until_ns_) disturbed_until_ns_ = until;
  if (phase_ == Phase::kOnBus && duration_ns > 0) go_bus_off(now_ns);
}

void EmulatedBusOff::advance(std::int64_t now_ns) noexcept {
  while (phase_ != Phase::kOnBus && now_ns >= next_ns_) {
    const std::int64_t t = next_ns_;
    if (phase_ == Phase::kBusOff) {
      can_frame restarted{};
      restarted.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
      set_frame_length(restarted, CAN_ERR_DLC);
      queue(restarted, t);
      ++restarts_;
      phase_ = Phase::kRecovering;
      next_ns_ = t + wait_ns_;
    } else if (t < disturbed_until_ns_) {
      go_bus_off(t);  // its first frame after the wait fails again
    } else {
      phase_ = Phase::kOnBus;
    }
  }
}

}  // namespace hitch::can
