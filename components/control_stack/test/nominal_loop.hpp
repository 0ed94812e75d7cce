#pragma once
// The stack against the nominal model in lockstep, for the stack's tests: paper eq. (1) with
// known slips (RK4, 10 ms), steering actuators with a 0.1 s lag, beta = theta - psi, and the
// sensors at their rates: fixes with 2 cm noise every 50 ms, angles and speed every 10 ms.
// It starts on the paper path, aligned with it. The same 100 Hz / 20 Hz / 5 Hz order as the HIL.
#include <cmath>
#include <memory>
#include <random>

#include "components/control_stack/control_stack.hpp"
#include "components/model/tractor_trailer_model.hpp"

namespace hitch::control_stack::testing {

struct Slips {
  double mu = 0.9;
  double kappa = 0.85;
  double eta = 0.9;
};

class NominalLoop {
 public:
  using Pose = model::TractorTrailerModel::State;
  static constexpr double kTick_s = 0.01;

  NominalLoop(const reference::Path& path, const ControlStackConfig& config, Slips slips = {}, unsigned seed = 7)
      : path_(path), slips_(slips), rng_(seed) {
    std::string error;
    // This plant is eq. (1) itself: its beta is theta - psi and delta_i turns the trailer.
    ControlStackConfig eq1 = config;
    eq1.trailer_joints = TrailerJoints::kPaperModel;
    stack = ControlStack::create(path, eq1, error);
    const auto tractor = path.at(2.4);
    const auto trailer = path.at(0.0);
    pose << tractor.x_m, tractor.y_m, tractor.heading_rad, trailer.x_m, trailer.y_m, trailer.heading_rad;
  }

  bool ready() const noexcept { return stack != nullptr; }
  nmhe::NmheStatus start() { return stack->start(fix(), sample()); }

  // One 10 ms tick: sense, every 5th tick the GPS period, every 20th the control sample (the
  // hook decides which control call), then the plant moves.
  // No heap use of its own, so that a test can count the stack's allocations around it.
  template <class Control>
  void tick(Control&& control) {
    const auto commands = stack->sense_step(sample());
    if (ticks_ > 0 && ticks_ % 5 == 0) stack->gps_step(fix(), 0.05);
    if (ticks_ % 20 == 0) control(*stack);
    advance(commands);
    ++ticks_;
  }
  void tick() {
    tick([](ControlStack& s) { s.control_step(nullptr); });
  }

  double tractor_error_m() const { return path_.closest(pose(0), pose(1)).distance_m; }
  double trailer_error_m() const { return path_.closest(pose(3), pose(4)).distance_m; }
  double time_s() const { return static_cast<double>(ticks_) * kTick_s; }

  std::unique_ptr<ControlStack> stack;
  Pose pose;
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double speed_mps = 1.0;

 private:
  double gauss(double s) { return std::normal_distribution<double>(0.0, s)(rng_); }

  GpsPositions fix() {
    return {pose(0) + gauss(0.02), pose(1) + gauss(0.02), pose(3) + gauss(0.02), pose(4) + gauss(0.02)};
  }
  SensorSample sample() {
    return {delta_t_rad + gauss(0.002), delta_i_rad + gauss(0.002), pose(2) - pose(5) + gauss(0.002),
            speed_mps + gauss(0.01)};
  }

  Pose rate(const Pose& x) const {
    model::TractorTrailerModel::Parameters p;
    p << speed_mps, x(2) - x(5), slips_.mu, slips_.kappa, slips_.eta;
    return model_.flow(x, model::TractorTrailerModel::Input(delta_t_rad, delta_i_rad), p);
  }

  void advance(const SteeringCommands& commands) {
    const double lag = 1.0 - std::exp(-kTick_s / 0.1);
    delta_t_rad += lag * (commands.delta_t_rad - delta_t_rad);
    delta_i_rad += lag * (commands.delta_i_rad - delta_i_rad);
    const double h = kTick_s;
    const Pose k1 = rate(pose);
    const Pose k2 = rate(pose + 0.5 * h * k1);
    const Pose k3 = rate(pose + 0.5 * h * k2);
    const Pose k4 = rate(pose + h * k3);
    pose += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

  const reference::Path& path_;
  Slips slips_;
  std::mt19937 rng_;
  model::TractorTrailerModel model_;
  long ticks_ = 0;
};

}  // namespace hitch::control_stack::testing
