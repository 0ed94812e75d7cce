#pragma once
// Small building blocks of the monitors: a condition that must hold for a time, and a
// first-order low-pass for noisy measurements. Plain values, no allocation.
#include <cmath>

namespace hitch::supervisor {

// True once `condition` has held continuously for at least required_s (PX4's hysteresis).
class Persistence {
 public:
  bool update(bool condition, double t_s, double required_s) noexcept {
    if (!condition) {
      holding_ = false;
      return false;
    }
    if (!holding_) {
      holding_ = true;
      since_s_ = t_s;
    }
    return t_s - since_s_ >= required_s;
  }
  void reset() noexcept { holding_ = false; }
  double since_s() const noexcept { return since_s_; }
  bool holding() const noexcept { return holding_; }

 private:
  bool holding_ = false;
  double since_s_ = 0.0;
};

// y += (x - y) dt / (tau + dt): stable for any dt; a non-finite x leaves y unchanged (the
// input monitor reports it), so one NaN cannot poison the filter.
class LowPass {
 public:
  double update(double x, double dt_s, double tau_s) noexcept {
    if (!std::isfinite(x)) return y_;
    if (!initialised_ || tau_s <= 0.0) {
      y_ = x;
      initialised_ = true;
      return y_;
    }
    y_ += (x - y_) * dt_s / (tau_s + dt_s);
    return y_;
  }
  double value() const noexcept { return y_; }
  bool initialised() const noexcept { return initialised_; }

 private:
  double y_ = 0.0;
  bool initialised_ = false;
};

inline double wrap_angle_rad(double angle_rad) noexcept {
  return std::remainder(angle_rad, 2.0 * 3.14159265358979323846);
}

}  // namespace hitch::supervisor
