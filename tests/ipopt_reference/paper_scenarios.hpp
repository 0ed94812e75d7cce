#pragma once
// The centralized paper problem (NOTES.md: Q diag(0.5, 0.5, 0) per body, R 5 on the steering
// minus the last measured steering, S diag(5, 5, 0); -35..35 deg, -25..25 deg; N 15, dt 0.2 s)
// on a straight eastbound path at 1 m/s with the nominal slips mu 0.9, kappa 0.85, eta 0.9, from
// initial states offset from it (yaw references 0, east). The trailer's reference is 2.4 m (l + L_i) behind the
// tractor's; v and beta are held over the horizon.
#include <numbers>
#include <string>
#include <vector>

#include "tests/ipopt_reference/centralized_nlp.hpp"

namespace hitch::ipopt_reference {

struct InitialOffset {
  std::string name;
  double lateral_m;
  double heading_deg;
};

inline const std::vector<InitialOffset>& paper_offsets() {
  static const std::vector<InitialOffset> offsets{
      {"OnPath", 0.0, 0.0},
      {"HalfMetreLeft", 0.5, 0.0},
      {"TenDegreesOff", 0.0, 10.0},
      {"QuarterMetreRightFiveDegrees", -0.25, 5.0},
      {"OneMetreRightHeadingTwentyDegreesAwayBoundsActive", -1.0, -20.0},
  };
  return offsets;
}

inline CentralizedNlp paper_problem(const InitialOffset& offset, double speed_mps = 1.0) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  constexpr double kTrailerBehind_m = 2.4;
  CentralizedNlp nlp;
  const double heading = offset.heading_deg * kDeg;
  nlp.initial_state << 0.0, offset.lateral_m, heading, -kTrailerBehind_m * std::cos(heading),
      offset.lateral_m - kTrailerBehind_m * std::sin(heading), heading;
  Parameters p;
  p << speed_mps, 0.0, 0.9, 0.85, 0.9;
  nlp.parameters.assign(static_cast<std::size_t>(nlp.horizon), p);
  for (int k = 0; k <= nlp.horizon; ++k) {
    const double s = speed_mps * nlp.interval_s * k;
    State reference;
    reference << s, 0.0, 0.0, s - kTrailerBehind_m, 0.0, 0.0;
    nlp.state_reference.push_back(reference);
  }
  nlp.input_reference.assign(static_cast<std::size_t>(nlp.horizon), Input::Zero());
  nlp.state_weight << 0.5, 0.5, 1e-6, 0.5, 0.5, 1e-6;  // yaw 1e-6 as hitch's NmpcConfig (paper: 0)
  nlp.input_weight << 5.0, 5.0;
  nlp.terminal_weight << 5.0, 5.0, 1e-6, 5.0, 5.0, 1e-6;
  nlp.input_lower << -35.0 * kDeg, -25.0 * kDeg;
  nlp.input_upper << 35.0 * kDeg, 25.0 * kDeg;
  return nlp;
}

}  // namespace hitch::ipopt_reference
