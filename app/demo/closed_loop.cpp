#include "app/demo/closed_loop.hpp"

#include <cmath>

namespace hitch::demo {

double trailer_offset_m(const model::VehicleGeometry& geometry) noexcept {
  return geometry.drawbar_length_m + geometry.trailer_length_m;
}

DemoResult run_demo(const reference::Path& path, const DemoOptions& options, const ocp::SolverClock& clock) {
  DemoResult result;
  const double sample_s = options.nmpc.interval_s;
  const int horizon = options.nmpc.intervals;
  if (!(options.speed_mps > 0.0) || !std::isfinite(options.speed_mps)) {
    result.error = "speed must be a positive number of m/s";
    return result;
  }
  auto controllers = control_stack::ControllerSet::create(options.controller, options.nmpc, result.error);
  if (!controllers) return result;

  reference::ReferenceConfig reference_config;
  reference_config.mode = options.reference;
  reference_config.tractor_wheelbase_m = options.nmpc.geometry.tractor_wheelbase_m;
  reference_config.node_dt_s = sample_s;
  reference_config.horizon = horizon;
  const auto tracking = reference::TrackingReference::create(path, reference_config, result.error);
  if (!tracking) return result;
  std::vector<reference::PathPoint> tractor_nodes(static_cast<std::size_t>(horizon) + 1);
  std::vector<reference::PathPoint> trailer_nodes(static_cast<std::size_t>(horizon) + 1);

  // On the path, aligned with it, hitch angle zero: the trailer centre at s = 0.
  const double offset_m = trailer_offset_m(options.nmpc.geometry);
  const reference::PathPoint tractor_start = path.at(offset_m);
  const reference::PathPoint trailer_start = path.at(0.0);
  State x0;
  x0 << tractor_start.x_m, tractor_start.y_m, tractor_start.heading_rad, trailer_start.x_m, trailer_start.y_m,
      trailer_start.heading_rad;
  NominalPlantConfig plant_config;
  plant_config.initial = x0;
  plant_config.slips = options.slips;
  plant_config.speed_mps = options.speed_mps;
  plant_config.step_s = options.plant_step_s;
  const auto made_plant = NominalPlant::create(plant_config, result.error);
  if (!made_plant) return result;
  NominalPlant& plant = *made_plant;

  const double time_limit_s = options.time_limit_s > 0.0
                                  ? options.time_limit_s
                                  : path.length_m() / (options.slips.longitudinal * options.speed_mps) + 30.0;
  const auto max_samples = static_cast<std::size_t>(time_limit_s / sample_s) + 1;
  std::vector<TimingSamples> timings;
  for (int i = 0; i < controllers->component_count(); ++i) timings.emplace_back(max_samples);

  nmpc::NodeSignals signals{options.speed_mps, 0.0, options.slips.longitudinal, options.slips.tractor_side,
                            options.slips.trailer_side};
  Steering applied = Steering::Zero();
  // Closest points for the error figures: the body's own point (the look-ahead mode's tracker
  // searches from the front axle, which is not what the error is measured from).
  double tractor_hint_s = offset_m;
  double trailer_hint_s = 0.0;

  for (std::size_t j = 0; j < max_samples; ++j) {
    const double t_s = static_cast<double>(j) * sample_s;
    const State& x = plant.state();
    const reference::ClosestPoint tractor_closest = path.closest_near(x(0), x(1), tractor_hint_s, 5.0);
    const reference::ClosestPoint trailer_closest = path.closest_near(x(3), x(4), trailer_hint_s, 5.0);
    tractor_hint_s = tractor_closest.point.s_m;
    trailer_hint_s = trailer_closest.point.s_m;
    if (tractor_closest.point.s_m >= path.length_m() - 1e-9) {
      result.completed = true;
      break;
    }
    if (t_s >= options.settle_s) {
      for (const auto& [closest, tracking_of] :
           {std::pair{&tractor_closest, &result.tractor}, std::pair{&trailer_closest, &result.trailer}}) {
        (closest->point.kind == reference::SegmentKind::kStraight ? tracking_of->straight : tracking_of->curve)
            .add(closest->distance_m);
        tracking_of->all.add(closest->distance_m);
      }
    }

    signals.hitch_angle_rad = plant.hitch_angle_rad();
    const reference::TrackedPoses poses{{x(0), x(1)}, x(2), {x(3), x(4)}};
    if (tracking->update(poses, options.speed_mps, tractor_nodes, trailer_nodes) != reference::ReferenceStatus::kOk) {
      result.error = "reference: non-finite plant state at t = " + std::to_string(t_s) + " s";
      break;
    }
    for (int k = 0; k <= horizon; ++k) {
      const reference::PathPoint& tractor = tractor_nodes[static_cast<std::size_t>(k)];
      const reference::PathPoint& trailer = trailer_nodes[static_cast<std::size_t>(k)];
      controllers->set_node(k,
                            {tractor.x_m, tractor.y_m, tractor.heading_rad, trailer.x_m, trailer.y_m,
                             trailer.heading_rad},
                            signals);
    }
    controllers->set_measured_steering({applied(0), applied(1)});
    if (j == 0) controllers->reset(x);
    const control_stack::SteeringReferences step = controllers->step(x, &clock);
    for (int i = 0; i < controllers->component_count(); ++i) {
      timings[static_cast<std::size_t>(i)].add(1e-3 * static_cast<double>(controllers->last_solve_ns(i)));
    }
    if (step.status != ocp::SolveStatus::kSuccess) ++result.failed_samples;
    applied << step.tractor_rad, step.trailer_rad;
    if (!applied.allFinite()) {
      result.error = "controller returned a non-finite steering at t = " + std::to_string(t_s) + " s";
      break;
    }
    plant.advance(applied, sample_s);
    result.samples = static_cast<int>(j) + 1;
    result.sim_time_s = t_s + sample_s;
  }
  if (!result.completed && result.error.empty()) result.error = "time limit reached before the path's end";
  for (int i = 0; i < controllers->component_count(); ++i) {
    result.controllers.push_back({controllers->component_name(i), timings[static_cast<std::size_t>(i)].summary()});
  }
  return result;
}

}  // namespace hitch::demo
