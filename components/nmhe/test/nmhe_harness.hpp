#pragma once
// Runs the simulated vehicle and the estimator in lockstep at the estimator's rate.
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "components/nmhe/moving_horizon_estimator.hpp"
#include "components/nmhe/test/tractor_trailer_sim.hpp"

namespace hitch::nmhe::testing {

struct Drive {
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
  double wheel_speed_mps = 1.0;
};

// An estimator the test needs; refused settings fail the test with their error.
inline std::unique_ptr<MovingHorizonEstimator> make_estimator(const NmheSettings& settings = {}) {
  std::string error;
  auto nmhe = MovingHorizonEstimator::create(settings, model::VehicleGeometry{}, error);
  if (!nmhe) throw std::runtime_error("MovingHorizonEstimator::create refused: " + error);
  return nmhe;
}

class Lockstep {
 public:
  Lockstep(const TrueSlips& slips, unsigned seed, const NmheSettings& settings = {}, double yaw_rad = 0.0)
      : sim(slips, seed, yaw_rad), owned_nmhe_(make_estimator(settings)), nmhe(*owned_nmhe_) {}

  // One tick: the vehicle moves one interval, then the estimator sees the (edited) frame.
  const Estimate& tick(const Drive& drive, const std::function<void(MeasurementFrame&)>& edit = {}) {
    sim.advance(nmhe.settings().interval_s, drive.tractor_steering_rad, drive.trailer_steering_rad,
                drive.wheel_speed_mps);
    time_s += nmhe.settings().interval_s;
    MeasurementFrame frame = sim.measure();
    if (edit) edit(frame);
    return nmhe.update(frame, time_s);
  }

  // Starts the estimator at the truth with the slips and yaws wrong by the given amounts.
  void start_with_errors(double yaw_error_rad, double trailer_yaw_error_rad, double slip_guess) {
    NmheVector x;
    x << sim.state(), slip_guess, slip_guess, slip_guess;
    x(kTractorYaw) += yaw_error_rad;
    x(kTrailerYaw) += trailer_yaw_error_rad;
    NmheVector std_dev;
    std_dev << 0.03, 0.03, 0.5, 0.03, 0.03, 0.5, 0.2, 0.2, 0.2;
    nmhe.initialize(x, std_dev, time_s);
  }

  double tractor_position_error_m() const {
    const Estimate& e = nmhe.estimate();
    return std::hypot(e.state(kTractorX) - sim.state()(0), e.state(kTractorY) - sim.state()(1));
  }
  double trailer_position_error_m() const {
    const Estimate& e = nmhe.estimate();
    return std::hypot(e.state(kTrailerX) - sim.state()(3), e.state(kTrailerY) - sim.state()(4));
  }
  double tractor_yaw_error_rad() const { return nmhe.estimate().state(kTractorYaw) - sim.state()(2); }
  double trailer_yaw_error_rad() const { return nmhe.estimate().state(kTrailerYaw) - sim.state()(5); }

  TractorTrailerSim sim;

 private:
  std::unique_ptr<MovingHorizonEstimator> owned_nmhe_;

 public:
  MovingHorizonEstimator& nmhe;
  double time_s = 0.0;
};

}  // namespace hitch::nmhe::testing
