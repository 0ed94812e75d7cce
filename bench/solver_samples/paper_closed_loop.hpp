#pragma once
// The paper scenario (hil/scenarios/paper-default.yaml) closed around the control stack on the
// kinematic model of paper eq. (1): the field-row path at 1 m/s, true slips mu 0.9, kappa 0.85,
// eta 0.9 with the heavier patch (0.8, 0.75, 0.8) from 40 m to 60 m of travel, RTK fixes with
// 2 cm noise every 50 ms, angles and speed every 10 ms, steering actuators with a 0.1 s lag,
// seed 1. The same 100 Hz / 20 Hz / 5 Hz order as the HIL. Deterministic: the same seed gives
// the same samples, so the instructions each solver spends per sample are reproducible.
#include <Eigen/Core>

#include <memory>
#include <random>

#include "components/control_stack/control_stack.hpp"
#include "components/model/tractor_trailer_model.hpp"
#include "contracts/path/path.hpp"

namespace hitch::bench {

class PaperClosedLoop {
 public:
  using Pose = model::TractorTrailerModel::State;
  static constexpr double kTick_s = 0.01;
  static constexpr int kGpsEvery = 5;       // 20 Hz
  static constexpr int kControlEvery = 20;  // 5 Hz

  PaperClosedLoop(const reference::Path& path, control_stack::ControllerSetKind controller, unsigned seed = 1);

  bool ready() const noexcept { return stack_ != nullptr; }
  nmhe::NmheStatus start();
  // The stop at the path's end requested (the tractor a braking distance from it) plus the
  // scenario's 5 s, or 240 s, whichever comes first.
  bool finished() const noexcept;
  bool past_end() const noexcept { return end_time_s_ >= 0.0; }

  // One 10 ms tick. `gps` runs the GPS period's call, `control` the control sample's; each gets
  // the stack, so that the caller can bracket exactly the calls it measures.
  template <class Gps, class Control>
  void tick(Gps&& gps, Control&& control) {
    const auto commands = stack_->sense_step(sample());
    if (ticks_ > 0 && ticks_ % kGpsEvery == 0) gps(*stack_, fix());
    if (ticks_ % kControlEvery == 0) control(*stack_);
    advance(commands);
    ++ticks_;
  }

  double time_s() const noexcept { return static_cast<double>(ticks_) * kTick_s; }
  double tractor_error_m() const noexcept { return path_.closest(pose_(0), pose_(1)).distance_m; }
  double trailer_error_m() const noexcept { return path_.closest(pose_(3), pose_(4)).distance_m; }
  control_stack::ControlStack& stack() noexcept { return *stack_; }
  const Pose& pose() const noexcept { return pose_; }

 private:
  struct Slips {
    double mu, kappa, eta;
  };
  Slips slips() const noexcept;
  double gauss(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng_); }
  control_stack::GpsPositions fix();
  control_stack::SensorSample sample();
  Pose rate(const Pose& x) const noexcept;
  void advance(const control_stack::SteeringCommands& commands) noexcept;

  const reference::Path& path_;
  std::unique_ptr<control_stack::ControlStack> stack_;
  std::mt19937 rng_;
  model::TractorTrailerModel model_;
  Pose pose_;
  double delta_t_rad_ = 0.0;
  double delta_i_rad_ = 0.0;
  double speed_mps_ = 1.0;
  double odometer_m_ = 0.0;
  double end_time_s_ = -1.0;
  long ticks_ = 0;
};

}  // namespace hitch::bench
