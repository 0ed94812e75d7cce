#pragma once
// What hitch needs from <linux/can.h> and <linux/can/error.h> on every kernel header it may be
// built against. Linux 5.11 renamed `can_frame::can_dlc` to `len` (keeping the old name in a
// union) and added `len8_dlc`; CAN_ERR_CNT arrived in 4.13. Older headers still describe the
// same kernel ABI, so the missing names are supplied here rather than refused.
#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>

#ifndef CAN_ERR_CNT
#define CAN_ERR_CNT 0x00000200U  // TX error counter in data[6], RX error counter in data[7]
#endif
#ifndef CAN_ERR_CRTL_ACTIVE
#define CAN_ERR_CRTL_ACTIVE 0x40  // recovered to error-active state
#endif

namespace hitch::can {

// The payload length of a frame, whichever name the header gives it.
template <typename Frame>
constexpr std::uint8_t frame_length(const Frame& frame) noexcept {
  if constexpr (requires { frame.len; }) {
    return frame.len;
  } else {
    return frame.can_dlc;
  }
}

template <typename Frame>
constexpr void set_frame_length(Frame& frame, std::uint8_t length) noexcept {
  if constexpr (requires { frame.len; }) {
    frame.len = length;
  } else {
    frame.can_dlc = length;
  }
}

// The raw DLC 9..15 of an 8-byte classic frame (0 where the header has no len8_dlc: the
// kernel then never reports one).
template <typename Frame>
constexpr std::uint8_t frame_len8_dlc(const Frame& frame) noexcept {
  if constexpr (requires { frame.len8_dlc; }) {
    return frame.len8_dlc;
  } else {
    return 0;
  }
}

template <typename Frame>
constexpr void set_frame_len8_dlc(Frame& frame, std::uint8_t dlc) noexcept {
  if constexpr (requires { frame.len8_dlc; }) frame.len8_dlc = dlc;
}

}  // namespace hitch::can
