#include "app/demo/nominal_plant.hpp"

#include <cmath>
#include <numbers>

#include "components/ocp/rk4.hpp"

namespace hitch::demo {

double hitch_angle_rad(const State& x, const model::VehicleGeometry& geometry) noexcept {
  const double rj2_x = x(3) + geometry.trailer_length_m * std::cos(x(5));
  const double rj2_y = x(4) + geometry.trailer_length_m * std::sin(x(5));
  const double drawbar_heading = std::atan2(x(1) - rj2_y, x(0) - rj2_x);
  return std::remainder(x(2) - drawbar_heading, 2.0 * std::numbers::pi);
}

std::unique_ptr<NominalPlant> NominalPlant::create(const NominalPlantConfig& config, std::string& error) {
  if (!config.initial.allFinite()) {
    error = "nominal plant: initial state must be finite";
    return nullptr;
  }
  if (!std::isfinite(config.speed_mps)) {
    error = "nominal plant: speed_mps must be finite";
    return nullptr;
  }
  if (!(config.step_s > 0.0) || !std::isfinite(config.step_s)) {
    error = "nominal plant: step_s must be finite and > 0";
    return nullptr;
  }
  return std::unique_ptr<NominalPlant>(new NominalPlant(config));
}

NominalPlant::NominalPlant(const NominalPlantConfig& config)
    : model_(config.geometry),
      slips_(config.slips),
      speed_mps_(config.speed_mps),
      step_s_(config.step_s),
      x_(config.initial) {}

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
