#include "app/demo/nominal_plant.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "components/ocp/rk4.hpp"

namespace hitch::demo {

double hitch_angle_rad(const State& x, const model::VehicleGeometry& geometry) noexcept {
  const double rj2_x = x(3) + geometry.trailer_length_m * std::cos(x(5));
  const double rj2_y = x(4) + geometry.trailer_length_m * std::sin(x(5));
  const double drawbar_heading = std::atan2(x(1) - rj2_y, x(0) - rj2_x);
  return std::remainder(x(2) - drawbar_heading, 2.0 * std::numbers::pi);
}

NominalPlant::NominalPlant(const State& initial, const PlantSlips& slips, double speed_mps, double step_s,
                           const model::VehicleGeometry& geometry)
    : model_(geometry),
      slips_(slips), speed_mps_(speed_mps), step_s_(step_s), x_(initial) {
  if (!initial.allFinite() || !std::isfinite(speed_mps) || !(step_s > 0.0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("nominal plant: initial state and speed must be finite, step_s > 0");
  }
}

void NominalPlant::advance(const Steering& steering, double duration_s) noexcept {
  const ocp::Rk4Integrator<model::TractorTrailerModel> integrator(model_, step_s_);
  const int steps = std::max(1, static_cast<int>(std::lround(duration_s / step_s_)));
  model::TractorTrailerModel::Parameters p;
  for (int i = 0; i < steps; ++i) {
    p << speed_mps_, demo::hitch_angle_rad(x_, model_.geometry()), slips_.longitudinal, slips_.tractor_side,
        slips_.trailer_side;
    x_ = integrator.step(x_, steering, p);
  }
}

}  // namespace hitch::demo
