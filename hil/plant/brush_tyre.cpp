#include "hil/plant/brush_tyre.hpp"

#include <cmath>

namespace hitch::hil {

double brush_lateral_force_n(double tan_alpha, double cornering_stiffness_n_per_rad, double friction,
                             double load_n) noexcept {
  const double limit_n = friction * load_n;
  if (!(limit_n > 0.0) || !(cornering_stiffness_n_per_rad > 0.0)) return 0.0;
  // r: the fraction of the full-sliding slip; F = limit (3r - 3r^2 + r^3) = limit (1 - (1 - r)^3).
  const double r = cornering_stiffness_n_per_rad * std::abs(tan_alpha) / (3.0 * limit_n);
  if (r >= 1.0) return std::copysign(limit_n, tan_alpha);
  const double rest = 1.0 - r;
  return std::copysign(limit_n * (1.0 - rest * rest * rest), tan_alpha);
}

}  // namespace hitch::hil
