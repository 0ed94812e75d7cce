#pragma once
// What a component's lifecycle functions and step return: a status, never an exception, on
// the control path (as ros2_control's return_type).
#include <cstdint>

namespace hitch::rt {

enum class ReturnCode : std::uint8_t {
  ok,
  timed_out,  // step only: the component gave up at its own deadline (a cooperative overrun)
  error,      // the component enters the error state and is no longer stepped
};

}  // namespace hitch::rt
