#pragma once
// `hitch demo`: the paper's path driven in closed loop by one of the controller sets of
// components/control_stack (cooperative cDiNMPC + iDiNMPC exchanging their plans with a
// one-sample delay, centralized, decentralized: the exchange is documented in its
// controller_set.hpp) on the nominal plant (nominal_plant.hpp), at 5 Hz. Per sample j (t = 0.2 j):
//   1. measure the plant's exact state and beta (from geometry, nominal_plant.hpp), v;
//   2. reference (reference/tracking_reference.hpp, preview or look-ahead) for both bodies;
//   3. the controllers' RTI with beta, v and the slips held over the horizon (beta is not
//      predicted), the last applied steering as the input reference;
//   4. the steering applied directly to the plant for 0.2 s (RK4, 0.01 s steps).
// Tracking error at each sample: Euclidean distance from the body's reference point (tractor
// rear-axle centre, trailer centre) to the closest path point (hinted search around the last
// one), classified straight/curve by the segment holding that point. The run ends when the
// tractor's closest point reaches the path's end.
#include <string>
#include <vector>

#include "components/control_stack/controller_set.hpp"
#include "app/demo/nominal_plant.hpp"
#include "app/demo/run_statistics.hpp"
#include "components/reference/tracking_reference.hpp"

namespace hitch::demo {

struct DemoOptions {
  control_stack::ControllerSetKind controller = control_stack::ControllerSetKind::kCooperative;
  reference::ReferenceMode reference = reference::ReferenceMode::kPreview;
  double speed_mps = 1.0;
  PlantSlips slips{};
  double plant_step_s = 0.01;
  double settle_s = 0.0;        // samples before this time are left out of the tracking figures
  double time_limit_s = 0.0;    // 0: path length / (mu v) + 30 s
  nmpc::NmpcConfig nmpc{};      // 15 intervals of 0.2 s: the sample time is nmpc.interval_s
};

struct ControllerReport {
  std::string name;
  TimingSummary solve_time;
};

struct DemoResult {
  bool completed = false;      // the tractor reached the path's end within the time limit
  std::string error;           // set-up failure, or why the run stopped early
  double sim_time_s = 0.0;
  int samples = 0;
  BodyTracking tractor;
  BodyTracking trailer;
  std::vector<ControllerReport> controllers;
  int failed_samples = 0;      // samples where any prepare or feedback status was not success
};

// Builds everything (the only allocations), then runs the loop. `clock` times the solvers.
DemoResult run_demo(const reference::Path& path, const DemoOptions& options, const ocp::SolverClock& clock);

// Trailer centre behind the tractor's rear-axle centre when both are aligned: l + L_i (the
// hitch RJ1 taken at the rear axle, the trailer centre at its axle, where its antenna sits).
double trailer_offset_m(const model::VehicleGeometry& geometry) noexcept;

}  // namespace hitch::demo
