#include "framework/can/can_bus_off_recovery.hpp"

namespace hitch::can {

const char* to_string(CanControllerState state) noexcept {
  switch (state) {
    case CanControllerState::kErrorActive: return "error_active";
    case CanControllerState::kErrorPassive: return "error_passive";
    case CanControllerState::kBusOff: return "bus_off";
    case CanControllerState::kRecovering: return "recovering";
  }
  return "unknown";
}

std::string validate(const CanRecoveryConfig& config) {
  // The DBC's Baudrate attribute is defined on 10 kbit/s .. 1 Mbit/s (classic CAN).
  if (config.bit_rate_bps < 10'000 || config.bit_rate_bps > 1'000'000) return "bit_rate_bps must be 10000..1000000";
  if (config.max_restarts < 1 || config.max_restarts > kMaxRestartBudget) {
    return "max_restarts must be 1.." + std::to_string(kMaxRestartBudget);
  }
  if (config.window_ns <= 0) return "window must be positive";
  return {};
}

std::int64_t iso_recovery_ns(std::uint32_t bit_rate_bps) noexcept {
  if (bit_rate_bps == 0) return 0;
  constexpr std::int64_t kRecessiveBits = 128 * 11;
  const std::int64_t rate = bit_rate_bps;
  return (kRecessiveBits * 1'000'000'000 + rate - 1) / rate;
}

CanBusOffRecovery::CanBusOffRecovery(const CanRecoveryConfig& config) noexcept
    : config_(config), wait_ns_(iso_recovery_ns(config.bit_rate_bps)) {}

bool CanBusOffRecovery::may_transmit() const noexcept {
  const CanControllerState s = status_.state;
  return !status_.gave_up && (s == CanControllerState::kErrorActive || s == CanControllerState::kErrorPassive);
}

std::uint32_t CanBusOffRecovery::count_in_window(std::int64_t now_ns) const noexcept {
  std::uint32_t n = 0;
  for (std::uint32_t k = 0; k < ring_count_; ++k) {
    if (now_ns - restart_ns_[k] < config_.window_ns) ++n;
  }
  return n;
}

void CanBusOffRecovery::restart(std::int64_t at_ns) noexcept {
  status_.state = CanControllerState::kRecovering;
  status_.recovery_done_ns = at_ns + wait_ns_;
  ++status_.restarts;
  // The restart resets both error counters (ISO 11898-1: bus-off recovery).
  status_.tx_error_count = 0;
  status_.rx_error_count = 0;
  restart_ns_[ring_next_] = at_ns;
  ring_next_ = (ring_next_ + 1) % restart_ns_.size();
  if (ring_count_ < restart_ns_.size()) ++ring_count_;
  status_.restarts_in_window = count_in_window(at_ns);
}

void CanBusOffRecovery::on_restart(std::int64_t at_ns) noexcept {
  advance(at_ns);
  if (status_.state == CanControllerState::kBusOff) restart(at_ns);
}

void CanBusOffRecovery::advance(std::int64_t now_ns) noexcept {
  if (status_.state == CanControllerState::kRecovering && now_ns >= status_.recovery_done_ns) {
    status_.state = CanControllerState::kErrorActive;
    status_.recovery_done_ns = -1;
    status_.outage_since_ns = -1;
    ++status_.recoveries;
  }
  status_.restarts_in_window = count_in_window(now_ns);
  const bool on_bus = status_.state == CanControllerState::kErrorActive || status_.state == CanControllerState::kErrorPassive;
  if (status_.gave_up && on_bus && status_.restarts_in_window == 0) status_.gave_up = false;
}

void CanBusOffRecovery::on_report(const CanErrorReport& report, std::int64_t at_ns) noexcept {
  advance(at_ns);
  if (report.has_error_counters) {
    status_.tx_error_count = report.tx_error_count;
    status_.rx_error_count = report.rx_error_count;
  }
  CanControllerState& state = status_.state;
  if (report.bus_off) {
    if (state != CanControllerState::kBusOff) ++status_.bus_offs;
    if (status_.outage_since_ns < 0) status_.outage_since_ns = at_ns;
    state = CanControllerState::kBusOff;
    status_.recovery_done_ns = -1;
    // Every restart of the window failed again: the budget is spent.
    if (!status_.gave_up && status_.restarts_in_window >= config_.max_restarts) {
      status_.gave_up = true;
      ++status_.give_ups;
    }
    return;
  }
  if (state == CanControllerState::kBusOff) {
    // Some controllers leave bus-off by themselves and report the state change instead.
    if (report.restarted || report.back_to_error_active) restart(at_ns);
    return;
  }
  // While recovering the counters are fresh: a passive report belongs to the outage before.
  if (state == CanControllerState::kRecovering) return;
  if (report.error_passive) {
    state = CanControllerState::kErrorPassive;
  } else if (report.back_to_error_active || report.restarted || report.error_warning) {
    state = CanControllerState::kErrorActive;  // warning is a level of error-active, not a state
  }
}

}  // namespace hitch::can
