#pragma once
// The tractor's wheel speed as the estimate implies it: the estimated rear-axle position's
// displacement along its heading over a window (GPS-anchored, independent of the encoder),
// divided by the estimated longitudinal slip mu (eq. 1: ground speed = mu v). It stands in for
// a speed sensor found stuck. Plain values, no allocation.
#include <algorithm>
#include <cmath>

#include "supervisor/supervisor_inputs.hpp"

namespace hitch::supervisor {

class EstimatedSpeed {
 public:
  explicit EstimatedSpeed(double window_s) noexcept : window_s_(window_s) {}

  // Every tick; returns the newest value (NaN until a window has passed with a valid estimate).
  double update(const EstimatorInput& est, bool estimate_valid, double t_s) noexcept {
    const bool finite = std::isfinite(est.tractor_x_m) && std::isfinite(est.tractor_y_m) &&
                        std::isfinite(est.tractor_yaw_rad) && std::isfinite(est.tractor_slip_mu);
    if (!estimate_valid || !finite) {
      anchored_ = false;
      return value_mps_;
    }
    if (!anchored_) {
      anchor(est, t_s);
      return value_mps_;
    }
    const double elapsed_s = t_s - anchor_s_;
    if (elapsed_s >= window_s_) {
      const double along_m = (est.tractor_x_m - anchor_x_m_) * std::cos(est.tractor_yaw_rad) +
                             (est.tractor_y_m - anchor_y_m_) * std::sin(est.tractor_yaw_rad);
      const double mu = std::max(est.tractor_slip_mu, 0.25);  // the estimator's lower slip bound
      value_mps_ = along_m / elapsed_s / mu;
      anchor(est, t_s);
    }
    return value_mps_;
  }
  double value_mps() const noexcept { return value_mps_; }

 private:
  void anchor(const EstimatorInput& est, double t_s) noexcept {
    anchored_ = true;
    anchor_s_ = t_s;
    anchor_x_m_ = est.tractor_x_m;
    anchor_y_m_ = est.tractor_y_m;
  }

  double window_s_;
  bool anchored_ = false;
  double anchor_s_ = 0.0;
  double anchor_x_m_ = 0.0;
  double anchor_y_m_ = 0.0;
  double value_mps_ = std::nan("");
};

}  // namespace hitch::supervisor
