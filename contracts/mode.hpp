#pragma once
// The supervisor's modes, ordered by severity: when several causes request a mode, the most
// severe request wins (as PX4's failsafe actions). Shared by the supervisor that decides the
// mode, the vehicle graph that runs its controller set, the HIL's judge and the operator.
#include <cstdint>

namespace hitch::contracts {

enum class Mode : std::uint8_t {
  kIdle = 0,       // not engaged: no controller drives the vehicle
  kCooperative,    // nominal: cDiNMPC tractor with iDiNMPC trailer (paper eqs. 8, 10)
  kCentralized,    // the alternative nominal mode (CeNMPC), chosen by configuration
  kDecentralized,  // decentralized MPC: cheaper, no plan exchange, reduced speed
  kSafeStop,       // decelerate to standstill on the path without the NMPC solvers
  kStopped,        // standstill, steering held, speed valve closed
};
inline constexpr int kModeCount = 6;

constexpr const char* to_string(Mode mode) noexcept {
  switch (mode) {
    case Mode::kIdle: return "IDLE";
    case Mode::kCooperative: return "COOPERATIVE";
    case Mode::kCentralized: return "CENTRALIZED";
    case Mode::kDecentralized: return "DECENTRALIZED";
    case Mode::kSafeStop: return "SAFE_STOP";
    case Mode::kStopped: return "STOPPED";
  }
  return "UNKNOWN";
}

constexpr bool more_severe(Mode a, Mode b) noexcept {
  return static_cast<std::uint8_t>(a) > static_cast<std::uint8_t>(b);
}
constexpr Mode most_severe(Mode a, Mode b) noexcept { return more_severe(a, b) ? a : b; }

// A tracking mode: one of the NMPC controller sets drives the vehicle along the path.
constexpr bool is_tracking(Mode mode) noexcept {
  return mode == Mode::kCooperative || mode == Mode::kCentralized || mode == Mode::kDecentralized;
}

}  // namespace hitch::contracts
