#include "components/nmhe/position_uncertainty.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::nmhe {

void PositionUncertainty::fixed(double drms_m, double yaw_std_rad) noexcept {
  fix_drms_m_ = std::isfinite(drms_m) ? drms_m : 0.0;
  yaw_std_rad_ = std::isfinite(yaw_std_rad) ? yaw_std_rad : 0.0;
  distance_m_ = 0.0;
}

void PositionUncertainty::predict(double distance_m) noexcept {
  if (std::isfinite(distance_m) && distance_m > 0.0) distance_m_ += distance_m;
}

double PositionUncertainty::drms_m(const DeadReckoningErrors& errors) const noexcept {
  const double d = distance_m_;
  const double along = errors.speed_scale_fraction * d;
  const double heading = yaw_std_rad_ * d;
  const double bend = 0.5 * errors.curvature_per_m * d * d;
  return std::sqrt(fix_drms_m_ * fix_drms_m_ + along * along + heading * heading + bend * bend);
}

double reported_drms(PositionUncertainty& u, bool fix_now, double covariance_drms_m, double yaw_std_rad,
                     double step_m, const DeadReckoningErrors& errors) noexcept {
  if (fix_now) {
    u.fixed(covariance_drms_m, yaw_std_rad);
    return covariance_drms_m;
  }
  u.predict(step_m);
  const double predicted = u.drms_m(errors);
  return std::isnan(covariance_drms_m) ? covariance_drms_m : std::max(covariance_drms_m, predicted);
}

}  // namespace hitch::nmhe
