#pragma once
// The demo's plant: the NOMINAL model of paper eq. (1) itself, integrated by RK4 in small steps
// with known slips (mu 0.9, kappa 0.85, eta 0.9 by default) and the steering applied directly.
//
// beta is an exogenous signal of the model; here it is computed from the simulated geometry,
// the angle at RJ1 between the tractor's heading and the drawbar:
//     RJ1 = (x_t, y_t)                        (the hitch taken at the tractor's rear axle)
//     RJ2 = (x_i, y_i) + L_i (cos psi, sin psi)  (the trailer's point L_i ahead of its axle)
//     beta = wrap(theta - atan2(RJ1_y - RJ2_y, RJ1_x - RJ2_x))
// It depends on positions only, so the trailer steering acts on psi' exactly as the model says
// (through eta delta_i), and a trailer that drifts sideways relative to the tractor sees beta
// change and is pulled back: the hitch couples the otherwise decoupled body positions. Aligned
// and l + L_i = 2.4 m behind the tractor, beta is zero. Recomputed at every plant step; the
// controllers hold the measured beta over their horizon.
#include <memory>
#include <string>

#include "components/model/tractor_trailer_model.hpp"

namespace hitch::demo {

using State = model::TractorTrailerModel::State;
using Steering = model::TractorTrailerModel::Input;  // (delta_t, delta_i) [rad]

struct PlantSlips {
  double longitudinal = 0.9;   // mu
  double tractor_side = 0.85;  // kappa
  double trailer_side = 0.9;   // eta
};

double hitch_angle_rad(const State& x, const model::VehicleGeometry& geometry = {}) noexcept;

struct NominalPlantConfig {
  State initial = State::Zero();
  PlantSlips slips;
  double speed_mps = 1.0;
  double step_s = 0.01;  // the integration step
  model::VehicleGeometry geometry;
};

class NominalPlant {
 public:
  // nullptr and `error` naming the setting when the initial state or the speed is not finite or
  // step_s is not a positive finite number.
  static std::unique_ptr<NominalPlant> create(const NominalPlantConfig& config, std::string& error);

  // Holds `steering` for duration_s (a whole number of plant steps, at least one).
  void advance(const Steering& steering, double duration_s) noexcept;

  const State& state() const noexcept { return x_; }
  double hitch_angle_rad() const noexcept { return demo::hitch_angle_rad(x_, model_.geometry()); }
  double speed_mps() const noexcept { return speed_mps_; }
  const PlantSlips& slips() const noexcept { return slips_; }

 private:
  explicit NominalPlant(const NominalPlantConfig& config);

  model::TractorTrailerModel model_;
  PlantSlips slips_;
  double speed_mps_;
  double step_s_;
  State x_;
};

}  // namespace hitch::demo
