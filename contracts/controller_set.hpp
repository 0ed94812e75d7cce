#pragma once
// Which controllers run, and the one mapping from the supervisor's mode to them (as
// ros2_control's controller manager selects a set). A mission names the tracking set it
// drives with; the mode decides which set runs now.
#include <cstdint>
#include <optional>
#include <string_view>

#include "contracts/mode.hpp"

namespace hitch::contracts {

// The NMPC sets that track the path: what a mission or scenario chooses.
enum class TrackingSet : std::uint8_t {
  kCooperative,    // cDiNMPC tractor + iDiNMPC trailer exchanging their plans
  kCentralized,    // CeNMPC
  kDecentralized,  // decentralized MPC pair, no plan exchange
};
inline constexpr TrackingSet kTrackingSets[] = {TrackingSet::kCooperative, TrackingSet::kCentralized,
                                                TrackingSet::kDecentralized};

// What a mode runs: a tracking set or one of the supervisor's own controllers.
enum class ControllerSet : std::uint8_t {
  kNone = 0,       // IDLE
  kCooperative,    // cDiNMPC tractor + iDiNMPC trailer
  kCentralized,    // CeNMPC
  kDecentralized,  // decentralized MPC pair
  kSafeStop,       // SafeStopController (pure pursuit or emergency straight)
  kHold,           // STOPPED: steering held, speed setpoint zero, valve closed
};

constexpr ControllerSet controller_set_of(Mode mode) noexcept {
  switch (mode) {
    case Mode::kIdle: return ControllerSet::kNone;
    case Mode::kCooperative: return ControllerSet::kCooperative;
    case Mode::kCentralized: return ControllerSet::kCentralized;
    case Mode::kDecentralized: return ControllerSet::kDecentralized;
    case Mode::kSafeStop: return ControllerSet::kSafeStop;
    case Mode::kStopped: return ControllerSet::kHold;
  }
  return ControllerSet::kNone;
}

// The tracking mode that runs a tracking set: a mission's nominal mode.
constexpr Mode tracking_mode(TrackingSet set) noexcept {
  switch (set) {
    case TrackingSet::kCooperative: return Mode::kCooperative;
    case TrackingSet::kCentralized: return Mode::kCentralized;
    case TrackingSet::kDecentralized: return Mode::kDecentralized;
  }
  return Mode::kCooperative;
}

// The tracking set a controller set runs; empty for the supervisor's own controllers.
constexpr std::optional<TrackingSet> tracking_set_of(ControllerSet set) noexcept {
  switch (set) {
    case ControllerSet::kCooperative: return TrackingSet::kCooperative;
    case ControllerSet::kCentralized: return TrackingSet::kCentralized;
    case ControllerSet::kDecentralized: return TrackingSet::kDecentralized;
    case ControllerSet::kNone:
    case ControllerSet::kSafeStop:
    case ControllerSet::kHold: break;
  }
  return std::nullopt;
}

constexpr const char* to_string(ControllerSet set) noexcept {
  switch (set) {
    case ControllerSet::kNone: return "none";
    case ControllerSet::kCooperative: return "cooperative";
    case ControllerSet::kCentralized: return "centralized";
    case ControllerSet::kDecentralized: return "decentralized";
    case ControllerSet::kSafeStop: return "safe_stop";
    case ControllerSet::kHold: return "hold";
  }
  return "unknown";
}

// The names of configuration files and the CLI: "cooperative", "centralized", "decentralized".
constexpr const char* to_string(TrackingSet set) noexcept {
  return to_string(controller_set_of(tracking_mode(set)));
}

// The tracking set of a name as to_string writes it; empty for any other name.
constexpr std::optional<TrackingSet> parse_tracking_set(std::string_view name) noexcept {
  for (const TrackingSet set : kTrackingSets) {
    if (name == to_string(set)) return set;
  }
  return std::nullopt;
}

}  // namespace hitch::contracts
