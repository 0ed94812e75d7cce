#pragma once
// A simulated tractor-trailer for the estimator's tests: paper eq. (1) with known slips,
// integrated by RK4 in 10 ms steps, and its sensors: RTK fixes with Gaussian noise, encoder
// speed, steering and hitch-angle sensors with noise and 1-degree quantization (section 4.2).
#include <cmath>
#include <numbers>
#include <random>

#include "components/model/tractor_trailer_model.hpp"
#include "components/nmhe/nmhe_types.hpp"

namespace hitch::nmhe::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

struct TrueSlips {
  double mu = 0.9;
  double kappa = 0.8;
  double eta = 0.85;
};

struct SensorNoise {
  double gps_std_m = 0.02;
  double speed_std_mps = 0.05;
  double angle_std_rad = 0.005;  // before the 1-degree quantization
};

class TractorTrailerSim {
 public:
  using State = model::TractorTrailerModel::State;

  TractorTrailerSim(const TrueSlips& slips, unsigned seed, double yaw_rad = 0.0, SensorNoise noise = {})
      : slips_(slips), noise_(noise), rng_(seed) {
    const double separation_m = 2.6;  // tractor antenna to trailer antenna
    state_ << 10.0, 5.0, yaw_rad, 10.0 - separation_m * std::cos(yaw_rad), 5.0 - separation_m * std::sin(yaw_rad),
        yaw_rad;
  }

  // Advances by dt_s with the given commands held; the trailer follows through the hitch:
  // beta = theta - psi - delta_i (the drawbar between the two joints).
  void advance(double dt_s, double tractor_steering_rad, double trailer_steering_rad, double wheel_speed_mps) {
    tractor_steering_rad_ = tractor_steering_rad;
    trailer_steering_rad_ = trailer_steering_rad;
    wheel_speed_mps_ = wheel_speed_mps;
    const int steps = static_cast<int>(std::lround(dt_s / 0.01));
    const double h = dt_s / steps;
    for (int s = 0; s < steps; ++s) {
      const State k1 = rate(state_);
      const State k2 = rate(state_ + 0.5 * h * k1);
      const State k3 = rate(state_ + 0.5 * h * k2);
      const State k4 = rate(state_ + h * k3);
      state_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }

  const State& state() const noexcept { return state_; }
  const TrueSlips& slips() const noexcept { return slips_; }
  double hitch_angle_rad() const noexcept { return hitch_angle(state_); }

  // Every sensor of the paper, sampled now.
  MeasurementFrame measure() {
    MeasurementFrame frame;
    frame.tractor_gps = PlanarFix{state_(0) + gauss(noise_.gps_std_m), state_(1) + gauss(noise_.gps_std_m)};
    frame.trailer_gps = PlanarFix{state_(3) + gauss(noise_.gps_std_m), state_(4) + gauss(noise_.gps_std_m)};
    frame.speed_mps = wheel_speed_mps_ + gauss(noise_.speed_std_mps);
    frame.tractor_steering_rad = quantized(tractor_steering_rad_ + gauss(noise_.angle_std_rad));
    frame.trailer_steering_rad = quantized(trailer_steering_rad_ + gauss(noise_.angle_std_rad));
    frame.hitch_angle_rad = quantized(hitch_angle(state_) + gauss(noise_.angle_std_rad));
    return frame;
  }

 private:
  double hitch_angle(const State& x) const noexcept { return x(2) - x(5) - trailer_steering_rad_; }

  State rate(const State& x) const {
    model::TractorTrailerModel::Parameters p;
    p << wheel_speed_mps_, hitch_angle(x), slips_.mu, slips_.kappa, slips_.eta;
    model::TractorTrailerModel::Input u(tractor_steering_rad_, trailer_steering_rad_);
    return model_.flow(x, u, p);
  }

  double gauss(double std_dev) { return std::normal_distribution<double>(0.0, std_dev)(rng_); }
  static double quantized(double angle_rad) { return std::round(angle_rad / kDeg) * kDeg; }

  model::TractorTrailerModel model_;
  TrueSlips slips_;
  SensorNoise noise_;
  std::mt19937 rng_;
  State state_;
  double tractor_steering_rad_ = 0.0;
  double trailer_steering_rad_ = 0.0;
  double wheel_speed_mps_ = 0.0;
};

}  // namespace hitch::nmhe::testing
