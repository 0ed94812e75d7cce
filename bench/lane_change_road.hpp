#pragma once
// The closed loop the NMPC benchmarks share (bm_nmpc.cpp, bm_coupled_nmpc.cpp): a straight road
// whose lane jumps 1.5 m sideways (alternately left and right) each time the tractor has
// travelled 5 m. Every node's reference, for both bodies, is the lane at the tractor's current
// position, so each jump reaches the controller at once and the steering saturates while the
// vehicle crosses over.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "components/nmpc/nmpc_controller.hpp"
#include "components/nmpc/test/nmpc_scenario.hpp"

namespace hitch::bench {

using Clock = std::chrono::steady_clock;

inline constexpr int kWarmupSamples = 50;     // 10 s: the cold start has settled into the lane changes
inline constexpr double kLaneLength_m = 5.0;  // travel between two lane shifts
inline constexpr double kLaneShift_m = 1.5;

inline double seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// The lateral position of the lane at distance x_m along the road.
inline double lane_y_m(double x_m) {
  return std::fmod(std::floor(x_m / kLaneLength_m), 2.0) != 0.0 ? kLaneShift_m : 0.0;
}

// The controller with the paper's default configuration; a benchmark cannot run without it.
template <class Controller>
std::unique_ptr<Controller> default_controller() {
  std::string error;
  auto controller = Controller::create(nmpc::NmpcConfig{}, error);
  if (!controller) {
    std::fprintf(stderr, "default NMPC configuration refused: %s\n", error.c_str());
    std::abort();
  }
  return controller;
}

// Node k's reference: each body's projection on the road, advanced by mu v dt per node, on
// the lane at the tractor's current position.
template <class Controller>
void set_lane_references(Controller& controller, const nmpc::testing::FullState& x) {
  const auto signals = nmpc::testing::nominal_signals();
  const double interval_s = controller.config().interval_s;
  const double lane_m = lane_y_m(x(0));
  for (int k = 0; k <= controller.horizon(); ++k) {
    const double ahead_m = signals.longitudinal_slip * signals.speed_mps * interval_s * k;
    nmpc::NodeReference r;
    r.tractor_x_m = x(0) + ahead_m;
    r.tractor_y_m = lane_m;
    r.trailer_x_m = x(3) + ahead_m;
    r.trailer_y_m = lane_m;
    controller.set_node(k, r, signals);
  }
}

}  // namespace hitch::bench
