#pragma once
// SocketCAN error frames (<linux/can/error.h>) decoded into plain flags, and the bus state
// they imply. The userspace buses emit the same error frames for their bus-off fault, so a
// receiver cannot tell an emulated bus-off from a real one.
#include <linux/can.h>

#include <cstdint>

namespace hitch::can {

enum class CanBusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };

const char* to_string(CanBusState state) noexcept;

struct CanErrorReport {
  bool tx_timeout = false;
  bool lost_arbitration = false;
  bool controller_problem = false;
  bool protocol_violation = false;
  bool transceiver_problem = false;
  bool no_ack = false;
  bool bus_off = false;
  bool bus_error = false;
  bool restarted = false;
  // Controller detail (data[1]): CAN_ERR_CRTL_* bits.
  bool rx_overflow = false;
  bool tx_overflow = false;
  bool error_warning = false;  // rx or tx warning level reached
  bool error_passive = false;  // rx or tx passive level reached
  bool back_to_error_active = false;
  std::uint8_t protocol_type = 0;      // data[2], CAN_ERR_PROT_*
  std::uint8_t protocol_location = 0;  // data[3], CAN_ERR_PROT_LOC_*
  std::uint8_t transceiver_status = 0; // data[4], CAN_ERR_TRX_*
  bool has_error_counters = false;     // CAN_ERR_CNT
  std::uint8_t tx_error_count = 0;     // data[6]
  std::uint8_t rx_error_count = 0;     // data[7]
};

inline bool is_error_frame(const can_frame& frame) noexcept { return (frame.can_id & CAN_ERR_FLAG) != 0; }

// Decodes an error frame; a frame without CAN_ERR_FLAG gives an all-false report.
CanErrorReport decode_error_frame(const can_frame& frame) noexcept;

// The error frames the userspace buses emit for their faults.
can_frame make_bus_off_error_frame() noexcept;
can_frame make_restarted_error_frame() noexcept;
can_frame make_rx_overflow_error_frame() noexcept;

// The bus state after a report, starting from `current`: bus-off wins; a restart or
// "back to error active" clears; otherwise the controller's passive or warning bits are the
// state (absolute, so passive -> warning lowers it); a report without state bits keeps it.
CanBusState next_bus_state(CanBusState current, const CanErrorReport& report) noexcept;

}  // namespace hitch::can
