#include "supervisor/monitors/stuck_sensor_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hitch::supervisor {

double StuckSensorMonitor::Frozen::update(double reading_now, double reference, double t_s, double min_s,
                                          double threshold) noexcept {
  if (!std::isfinite(reading_now) || !std::isfinite(reference)) {
    seen = false;
    return 0.0;
  }
  // Exact comparison on purpose: a live sensor's noise changes the value every sample.
  if (!seen || reading_now != reading) {
    seen = true;
    reading = reading_now;
    reference_at_change = reference;
    away = false;
    return 0.0;
  }
  // What the reading follows has moved away from where it froze and from the reading itself;
  // the reading then had min_s to follow (a vehicle needs time to change speed).
  const double moved = std::min(std::abs(reference - reference_at_change), std::abs(reference - reading));
  if (moved <= threshold) {
    away = false;
    return 0.0;
  }
  if (!away) {
    away = true;
    away_since_s = t_s;
  }
  return t_s - away_since_s >= min_s ? moved : 0.0;
}

void StuckSensorMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  if (ctx.measurements_held) {
    // Held values neither move nor follow the estimate: the residual tests start afresh when
    // the data flows again. The frozen tests keep the reading and where its reference was when
    // it froze (a reading that comes back unchanged is still the one that froze: campaign run
    // 86, a speed sensor stuck through a bus-off and the stop after it), and only restart the
    // time it must stay away.
    hitch_frozen_.away = false;
    hitch_frozen_mechanical_.away = false;
    speed_frozen_.away = false;
    hitch_residual_.reset();
    speed_residual_.reset();
    hitch_prediction_.anchored = false;
    anchored_ = false;
    speed_residual_high_ = false;
    return;
  }
  const EstimatorInput& est = in.estimator;
  // A late estimator's pose stands still while the vehicle moves: no evidence either way.
  const SolverInput& estimator = in.solvers[static_cast<std::size_t>(SolverSlot::kEstimator)];
  const bool usable = ctx.estimate_valid && !est.dead_reckoning && !(estimator.present && estimator.overrun);

  // Hitch angle: what the estimate says the sensor should read (HitchGeometry). The drawbar's
  // reading needs the measured trailer steering; without it neither test can judge.
  double implied_beta_rad = wrap_angle_rad(est.tractor_yaw_rad - est.trailer_yaw_rad);
  bool hitch_usable = usable;
  if (config_.hitch_geometry == HitchGeometry::kDrawbar) {
    const double eta = std::isfinite(est.trailer_slip_eta) ? est.trailer_slip_eta : 1.0;
    implied_beta_rad = wrap_angle_rad(implied_beta_rad + eta * in.measured.trailer_steering_rad);
    hitch_usable = hitch_usable && std::isfinite(in.measured.trailer_steering_rad);
  }
  // A NaN reading is the input monitor's fault, not evidence against the sensor: the residual
  // would compare the filter's held value with a moving estimate.
  hitch_usable = hitch_usable && std::isfinite(in.measured.hitch_angle_rad);
  const double residual_rad = wrap_angle_rad(ctx.filtered.hitch_angle_rad - implied_beta_rad);
  if (hitch_residual_.update(hitch_usable && std::abs(residual_rad) > config_.hitch_residual_rad, ctx.t_s,
                             config_.residual_s)) {
    out.report(Fault::kSensorStuck, "hitch_angle", residual_rad, config_.hitch_residual_rad);
  }
  const double hitch_moved_rad =
      hitch_frozen_.update(in.measured.hitch_angle_rad, hitch_usable ? implied_beta_rad : std::numeric_limits<double>::quiet_NaN(),
                           ctx.t_s, config_.frozen_min_s, config_.frozen_angle_rad);
  if (hitch_moved_rad > config_.frozen_angle_rad) {
    out.report(Fault::kSensorStuck, "hitch_angle", hitch_moved_rad, config_.frozen_angle_rad);
  }

  // The same frozen test against the drawbar's mechanics with the trailer steering taken one
  // to one (beta = theta - psi + delta_i for the trailer body's heading psi): the estimate's
  // eta is fitted to the readings, and a frozen reading drives it down until the implied angle
  // agrees with the frozen one (from 0.75 to 0.26 over 20 s on a straight with the trailer
  // steering at -2 deg), which hides the departure from the test above.
  if (config_.hitch_geometry == HitchGeometry::kDrawbar) {
    const double mechanical_beta_rad =
        wrap_angle_rad(est.tractor_yaw_rad - est.trailer_yaw_rad + ctx.filtered.trailer_steering_rad);
    const double mechanical_moved_rad = hitch_frozen_mechanical_.update(
        in.measured.hitch_angle_rad, hitch_usable ? mechanical_beta_rad : std::numeric_limits<double>::quiet_NaN(),
        ctx.t_s, config_.frozen_min_s, config_.frozen_angle_rad);
    if (mechanical_moved_rad > config_.frozen_angle_rad) {
      out.report(Fault::kSensorStuck, "hitch_angle", mechanical_moved_rad, config_.frozen_angle_rad);
    }
  }

  const double predicted_away_rad = predict_hitch(in, ctx, hitch_usable);
  if (hitch_prediction_.away.update(predicted_away_rad > config_.frozen_model_angle_rad, ctx.t_s,
                                    config_.frozen_model_min_s)) {
    out.report(Fault::kSensorStuck, "hitch_angle", predicted_away_rad, config_.frozen_model_angle_rad);
  }

  evaluate_speed_residual(in, ctx, usable);
  if (speed_residual_.update(speed_residual_high_, ctx.t_s, config_.residual_s)) {
    out.report(Fault::kSensorStuck, "speed", speed_residual_mps_, speed_residual_limit_mps_);
  }
  const double speed_moved_mps = speed_frozen_.update(in.measured.speed_mps, ctx.applied.speed_setpoint_mps, ctx.t_s,
                                                      config_.frozen_min_s, config_.frozen_speed_mps);
  if (ctx.engaged() && speed_moved_mps > config_.frozen_speed_mps) {
    out.report(Fault::kSensorStuck, "speed", speed_moved_mps, config_.frozen_speed_mps);
  }
}

double StuckSensorMonitor::hitch_step_rad(double hitch_rad, const SupervisorInputs& in, const MonitorContext& ctx,
                                          double tractor_yaw_step_rad, double steering_step_rad) const noexcept {
  // Eq. 1: psi' = mu v / L_i sin(joint) - l / L_i theta' cos(joint), the joint angle being
  // eta delta_i + theta - psi; the drawbar's potentiometer reads the joint angle itself, the
  // paper model's reading theta - psi.
  const EstimatorInput& est = in.estimator;
  const double eta = std::isfinite(est.trailer_slip_eta) ? est.trailer_slip_eta : 1.0;
  const double mu = std::isfinite(est.tractor_slip_mu) ? est.tractor_slip_mu : 1.0;
  const bool drawbar = config_.hitch_geometry == HitchGeometry::kDrawbar;
  const double joint_rad = drawbar ? hitch_rad : hitch_rad + eta * ctx.filtered.trailer_steering_rad;
  const double trailer_yaw_step_rad =
      (mu * ctx.filtered.speed_mps * std::sin(joint_rad) * ctx.dt_s -
       config_.drawbar_length_m * std::cos(joint_rad) * tractor_yaw_step_rad) /
      config_.trailer_length_m;
  return tractor_yaw_step_rad - trailer_yaw_step_rad + (drawbar ? eta * steering_step_rad : 0.0);
}

double StuckSensorMonitor::predict_hitch(const SupervisorInputs& in, const MonitorContext& ctx,
                                         bool hitch_usable) noexcept {
  HitchPrediction& p = hitch_prediction_;
  const EstimatorInput& est = in.estimator;
  const double reading = in.measured.hitch_angle_rad;
  const double steering_rad = ctx.filtered.trailer_steering_rad;
  if (!hitch_usable || !std::isfinite(est.tractor_yaw_rad) || !std::isfinite(steering_rad) ||
      !std::isfinite(ctx.filtered.speed_mps)) {
    p.anchored = false;
    return 0.0;
  }
  if (!p.anchored || reading != p.reading) {
    p.anchored = true;
    p.reading = reading;
    p.predicted_rad = reading;
    p.tractor_yaw_rad = est.tractor_yaw_rad;
    p.trailer_steering_rad = steering_rad;
    return 0.0;
  }
  const double tractor_yaw_step_rad = wrap_angle_rad(est.tractor_yaw_rad - p.tractor_yaw_rad);
  const double steering_step_rad = steering_rad - p.trailer_steering_rad;
  p.tractor_yaw_rad = est.tractor_yaw_rad;
  p.trailer_steering_rad = steering_rad;
  p.predicted_rad += hitch_step_rad(p.predicted_rad, in, ctx, tractor_yaw_step_rad, steering_step_rad);
  return std::abs(wrap_angle_rad(p.predicted_rad - reading));
}

void StuckSensorMonitor::evaluate_speed_residual(const SupervisorInputs& in, const MonitorContext& ctx,
                                                 bool usable) noexcept {
  const EstimatorInput& est = in.estimator;
  if (!usable) {
    anchored_ = false;
    speed_residual_high_ = false;
    return;
  }
  if (!anchored_) {
    anchored_ = true;
    anchor_s_ = ctx.t_s;
    anchor_x_m_ = est.tractor_x_m;
    anchor_y_m_ = est.tractor_y_m;
    distance_measured_m_ = 0.0;
    return;
  }
  if (!std::isfinite(in.measured.speed_mps)) {
    // A window with a NaN sample under-counts the encoder's distance: it is not judged (a NaN
    // burst is the input monitor's fault, not a stuck sensor); the next window starts afresh.
    anchored_ = false;
    speed_residual_high_ = false;
    return;
  }
  distance_measured_m_ += std::abs(in.measured.speed_mps) * ctx.dt_s;
  const double span_s = ctx.t_s - anchor_s_;
  if (span_s < config_.ground_speed_window_s) return;
  const double ground_mps = std::hypot(est.tractor_x_m - anchor_x_m_, est.tractor_y_m - anchor_y_m_) / span_s;
  const double measured_mps = distance_measured_m_ / span_s;
  speed_residual_mps_ = measured_mps - ground_mps;
  speed_residual_limit_mps_ = config_.speed_residual_mps + config_.speed_residual_ratio * measured_mps;
  speed_residual_high_ = std::abs(speed_residual_mps_) > speed_residual_limit_mps_;
  anchor_s_ = ctx.t_s;
  anchor_x_m_ = est.tractor_x_m;
  anchor_y_m_ = est.tractor_y_m;
  distance_measured_m_ = 0.0;
}

}  // namespace hitch::supervisor
