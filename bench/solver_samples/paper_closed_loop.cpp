#include "bench/solver_samples/paper_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hitch::bench {
namespace {
constexpr double kSpeed_mps = 1.0;
constexpr double kGpsSigma_m = 0.02;
constexpr double kAngleSigma_rad = 0.002;
constexpr double kSpeedSigma_mps = 0.01;
constexpr double kSteeringLag_s = 0.1;
constexpr double kPatchFrom_m = 40.0;
constexpr double kPatchTo_m = 60.0;
constexpr double kAfterEnd_s = 5.0;
// The stop at the path's end as the vehicle supervisor makes it (supervisor_component.cpp):
// requested when the tractor is a braking distance from the end (0.5 s of reaction at speed,
// then 0.5 m/s^2), so the vehicle stands at the end instead of driving past it with every node
// of its reference on the end point.
constexpr double kStopReaction_s = 0.5;
constexpr double kStopDecel_mps2 = 0.5;
constexpr double kBrakingDistance_m = kSpeed_mps * kStopReaction_s + kSpeed_mps * kSpeed_mps / (2.0 * kStopDecel_mps2);
constexpr double kMaxDuration_s = 240.0;
// The tractor's start along the path ahead of the trailer's (the bodies' spacing in eq. 1).
constexpr double kTractorAhead_m = 2.4;
}  // namespace

PaperClosedLoop::PaperClosedLoop(const reference::Path& path, control_stack::ControllerSetKind controller,
                                 unsigned seed)
    : path_(path), rng_(seed) {
  control_stack::ControlStackConfig config;
  config.controller = controller;
  config.trailer_joints = control_stack::TrailerJoints::kPaperModel;  // this plant is eq. (1) itself
  config.planned_speed_mps = kSpeed_mps;
  std::string error;
  stack_ = control_stack::ControlStack::create(path, config, error);
  const auto tractor = path.at(kTractorAhead_m);
  const auto trailer = path.at(0.0);
  pose_ << tractor.x_m, tractor.y_m, tractor.heading_rad, trailer.x_m, trailer.y_m, trailer.heading_rad;
  if (stack_) stack_->set_speed_setpoint(kSpeed_mps);
}

nmhe::NmheStatus PaperClosedLoop::start() { return stack_->start(fix(), sample()); }

bool PaperClosedLoop::finished() const noexcept {
  return time_s() >= kMaxDuration_s || (end_time_s_ >= 0.0 && time_s() >= end_time_s_ + kAfterEnd_s);
}

PaperClosedLoop::Slips PaperClosedLoop::slips() const noexcept {
  if (odometer_m_ >= kPatchFrom_m && odometer_m_ < kPatchTo_m) return {0.8, 0.75, 0.8};
  return {0.9, 0.85, 0.9};
}

control_stack::GpsPositions PaperClosedLoop::fix() {
  return {pose_(0) + gauss(kGpsSigma_m), pose_(1) + gauss(kGpsSigma_m), pose_(3) + gauss(kGpsSigma_m),
          pose_(4) + gauss(kGpsSigma_m)};
}

control_stack::SensorSample PaperClosedLoop::sample() {
  return {delta_t_rad_ + gauss(kAngleSigma_rad), delta_i_rad_ + gauss(kAngleSigma_rad),
          pose_(2) - pose_(5) + gauss(kAngleSigma_rad), speed_mps_ + gauss(kSpeedSigma_mps)};
}

PaperClosedLoop::Pose PaperClosedLoop::rate(const Pose& x) const noexcept {
  const Slips s = slips();
  model::TractorTrailerModel::Parameters p;
  p << speed_mps_, x(2) - x(5), s.mu, s.kappa, s.eta;
  return model_.flow(x, model::TractorTrailerModel::Input(delta_t_rad_, delta_i_rad_), p);
}

void PaperClosedLoop::advance(const control_stack::SteeringCommands& commands) noexcept {
  const double lag = 1.0 - std::exp(-kTick_s / kSteeringLag_s);
  delta_t_rad_ += lag * (commands.delta_t_rad - delta_t_rad_);
  delta_i_rad_ += lag * (commands.delta_i_rad - delta_i_rad_);
  const double h = kTick_s;
  const Pose k1 = rate(pose_);
  const Pose k2 = rate(pose_ + 0.5 * h * k1);
  const Pose k3 = rate(pose_ + 0.5 * h * k2);
  const Pose k4 = rate(pose_ + h * k3);
  const Pose before = pose_;
  pose_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  odometer_m_ += std::hypot(pose_(0) - before(0), pose_(1) - before(1));
  if (end_time_s_ < 0.0 && path_.closest(pose_(0), pose_(1)).point.s_m >= path_.length_m() - kBrakingDistance_m) {
    end_time_s_ = time_s();
    stack_->set_speed_setpoint(0.0);
  }
  if (end_time_s_ >= 0.0 && time_s() >= end_time_s_ + kStopReaction_s) {
    speed_mps_ = std::max(0.0, speed_mps_ - kStopDecel_mps2 * kTick_s);
  }
}

}  // namespace hitch::bench
