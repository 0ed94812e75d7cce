#include "hil/plant/slip_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hitch::hil {
namespace {

// 0 outside the patch, 1 inside it after the entry ramp, linear on the ramps (centred on the
// patch's bounds, so a patch of its own length still reaches its value at its middle).
double patch_weight(const SlipPatch& patch, double s, double ramp_m) noexcept {
  if (ramp_m <= 0.0) return (s >= patch.from_m && s < patch.to_m) ? 1.0 : 0.0;
  const double in = std::clamp((s - patch.from_m) / ramp_m + 0.5, 0.0, 1.0);
  const double out = std::clamp((patch.to_m - s) / ramp_m + 0.5, 0.0, 1.0);
  return std::min(in, out);
}

double blend(double base, const std::optional<double>& patch_value, double weight) noexcept {
  return patch_value ? base + weight * (*patch_value - base) : base;
}

}  // namespace

PlantSlips slips_at(const SlipFieldConfig& c, double distance_m, double wheel_speed_mps) noexcept {
  PlantSlips s{c.mu, c.kappa, c.eta, c.friction, c.stiffness_scale};
  for (const auto& patch : c.patches) {
    const double w = patch_weight(patch, distance_m, c.ramp_m);
    if (w <= 0.0) continue;
    s.mu = blend(s.mu, patch.mu, w);
    s.kappa = blend(s.kappa, patch.kappa, w);
    s.eta = blend(s.eta, patch.eta, w);
    s.friction = blend(s.friction, patch.friction, w);
    s.stiffness_scale = blend(s.stiffness_scale, patch.stiffness_scale, w);
  }
  const double wave = c.undulation_amplitude * std::sin(2.0 * std::numbers::pi * distance_m / c.undulation_wavelength_m);
  const double speed = std::abs(wheel_speed_mps);
  s.mu = std::clamp(s.mu + wave - c.mu_loss_per_mps * speed, 0.25, 1.0);
  s.kappa = std::clamp(s.kappa + wave - c.side_slip_loss_per_mps * speed, 0.25, 1.0);
  s.eta = std::clamp(s.eta - wave - c.side_slip_loss_per_mps * speed, 0.25, 1.0);
  return s;
}

}  // namespace hitch::hil
