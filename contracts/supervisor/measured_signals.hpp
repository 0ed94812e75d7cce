#pragma once
// What the supervisor reads from the low-level loops and the vehicle graph publishes with its
// output (the HIL's trace compares it with the plant's truth).
namespace hitch::supervisor {

// The newest measured values the low-level loops see (raw: NaN is possible and a fault).
struct MeasuredSignals {
  double speed_mps = 0.0;
  double hitch_angle_rad = 0.0;  // beta at RJ1
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
};

}  // namespace hitch::supervisor
