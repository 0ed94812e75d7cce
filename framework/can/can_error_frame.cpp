#include "framework/can/can_error_frame.hpp"

#include "framework/can/can_frame_compat.hpp"

namespace hitch::can {

const char* to_string(CanBusState state) noexcept {
  switch (state) {
    case CanBusState::kErrorActive: return "error_active";
    case CanBusState::kErrorWarning: return "error_warning";
    case CanBusState::kErrorPassive: return "error_passive";
    case CanBusState::kBusOff: return "bus_off";
  }
  return "unknown";
}

CanErrorReport decode_error_frame(const can_frame& frame) noexcept {
  CanErrorReport report;
  if (!is_error_frame(frame)) return report;
  const canid_t classes = frame.can_id & CAN_ERR_MASK;
  report.tx_timeout = (classes & CAN_ERR_TX_TIMEOUT) != 0;
  report.lost_arbitration = (classes & CAN_ERR_LOSTARB) != 0;
  report.controller_problem = (classes & CAN_ERR_CRTL) != 0;
  report.protocol_violation = (classes & CAN_ERR_PROT) != 0;
  report.transceiver_problem = (classes & CAN_ERR_TRX) != 0;
  report.no_ack = (classes & CAN_ERR_ACK) != 0;
  report.bus_off = (classes & CAN_ERR_BUSOFF) != 0;
  report.bus_error = (classes & CAN_ERR_BUSERROR) != 0;
  report.restarted = (classes & CAN_ERR_RESTARTED) != 0;
  if (report.controller_problem) {
    const std::uint8_t crtl = frame.data[1];
    report.rx_overflow = (crtl & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    report.tx_overflow = (crtl & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
    report.error_warning = (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    report.error_passive = (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    report.back_to_error_active = (crtl & CAN_ERR_CRTL_ACTIVE) != 0;
  }
  if (report.protocol_violation) {
    report.protocol_type = frame.data[2];
    report.protocol_location = frame.data[3];
  }
  if (report.transceiver_problem) report.transceiver_status = frame.data[4];
  if ((classes & CAN_ERR_CNT) != 0) {
    report.has_error_counters = true;
    report.tx_error_count = frame.data[6];
    report.rx_error_count = frame.data[7];
  }
  return report;
}

namespace {
can_frame error_frame(canid_t classes) noexcept {
  can_frame frame{};
  frame.can_id = CAN_ERR_FLAG | classes;
  set_frame_length(frame, CAN_ERR_DLC);
  return frame;
}
}  // namespace

can_frame make_bus_off_error_frame() noexcept { return error_frame(CAN_ERR_BUSOFF); }
can_frame make_restarted_error_frame() noexcept { return error_frame(CAN_ERR_RESTARTED); }
can_frame make_rx_overflow_error_frame() noexcept {
  can_frame frame = error_frame(CAN_ERR_CRTL);
  frame.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  return frame;
}

CanBusState next_bus_state(CanBusState current, const CanErrorReport& report) noexcept {
  if (report.bus_off) return CanBusState::kBusOff;
  if (report.restarted || report.back_to_error_active) return CanBusState::kErrorActive;
  // The kernel's can_change_state() puts the new state of the worse of tx and rx in data[1]:
  // the bits are the state now, not a rise, so passive -> warning is a real drop.
  if (report.error_passive) return CanBusState::kErrorPassive;
  if (report.error_warning) return CanBusState::kErrorWarning;
  return current;  // an overflow-only controller frame, a protocol error...: no state news
}

}  // namespace hitch::can
