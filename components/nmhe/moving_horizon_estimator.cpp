// The one instantiation of the OCP solver for the estimator's problem, and the estimator.
#include "components/nmhe/moving_horizon_estimator.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "components/nmhe/measurement_screen.hpp"
#include "components/ocp/ocp_solver_impl.hpp"

template class hitch::ocp::OcpSolver<hitch::nmhe::NmheProblem>;

namespace hitch::nmhe {

namespace {

using Parameters = NmheModel::Parameters;

ocp::OcpSettings<NmheProblem> solver_settings(const NmheSettings& s) {
  ocp::OcpSettings<NmheProblem> out;
  out.horizon = s.horizon;
  out.interval_s = s.interval_s;
  out.integrator_substeps = s.integrator_substeps;
  // Unit weights: the per-node square-root weights are in the outputs (nmhe_model.hpp).
  out.stage_weight.setOnes();
  out.terminal_weight.setOnes();
  // No inequalities: the slips are bounded by their logit map and the steering inputs by
  // the screening of their measurements, so each QP is one Riccati solve.
  out.input_lower.setConstant(-ocp::kInfinity);
  out.input_upper.setConstant(ocp::kInfinity);
  out.state_lower.setConstant(-ocp::kInfinity);
  out.state_upper.setConstant(ocp::kInfinity);
  out.initial_state_fixed = false;
  return out;
}

Parameters node_parameters(const NodeMeasurement& node) noexcept {
  Parameters p;
  p << node.speed_mps, node.hitch_angle_rad, node.sqrt_weight;
  return p;
}

double drms(const Covariance& p, int first) noexcept { return std::sqrt(p(first, first) + p(first + 1, first + 1)); }

}  // namespace

std::unique_ptr<MovingHorizonEstimator> MovingHorizonEstimator::create(const NmheSettings& settings,
                                                                       const model::VehicleGeometry& geometry,
                                                                       std::string& error) {
  error = validate(settings);
  if (!error.empty()) {
    error = "NmheSettings: " + error;
    return nullptr;
  }
  return std::unique_ptr<MovingHorizonEstimator>(new MovingHorizonEstimator(settings, geometry));
}

MovingHorizonEstimator::MovingHorizonEstimator(const NmheSettings& settings, const model::VehicleGeometry& geometry)
    : settings_(settings),
      model_(geometry, SlipMap{settings_.slip_min, settings_.slip_max}),
      integrator_(model_, settings_.interval_s, settings_.integrator_substeps),
      solver_(model_, solver_settings(settings_)),
      nodes_(static_cast<std::size_t>(settings_.horizon) + 1) {
  rti_.max_iterations = 1;  // real-time iteration: one Gauss-Newton step per tick
  rti_.step_tolerance = 0.0;
  rti_.shift_first = true;
  rti_.qp_budget.max_iterations = settings_.qp_max_iterations;
  rti_.qp_budget.tolerance = settings_.qp_tolerance;
  const double dt = settings_.interval_s;
  const double pos = settings_.position_process_std_m * settings_.position_process_std_m * dt;
  const double yaw = settings_.yaw_process_std_rad * settings_.yaw_process_std_rad * dt;
  process_variance_ << pos, pos, yaw, pos, pos, yaw, 0.0, 0.0, 0.0;
}

// The slip random walk in logit coordinates at the current estimate, capped near the bounds.
void MovingHorizonEstimator::update_logit_process_variance(const NmheVector& window_state) noexcept {
  const double dt = settings_.interval_s;
  const double slip_variance = settings_.slip_process_std * settings_.slip_process_std * dt;
  const double cap = settings_.max_logit_process_std * settings_.max_logit_process_std * dt;
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) {
    const double d = model_.slip_map().derivative(window_state(i));
    process_variance_(i) = d * d * cap > slip_variance ? slip_variance / (d * d) : cap;
  }
}

NmheVector MovingHorizonEstimator::to_window(const NmheVector& state) const noexcept {
  NmheVector out = state;
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) out(i) = model_.slip_map().logit(state(i));
  return out;
}

Covariance MovingHorizonEstimator::to_window_covariance(const NmheVector& window_state, const NmheVector& std_dev) const noexcept {
  NmheVector window_std = std_dev;
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) {
    window_std(i) = std_dev(i) / std::max(model_.slip_map().derivative(window_state(i)), 1e-6);
  }
  return window_std.cwiseProduct(window_std).asDiagonal();
}

NodeMeasurement MovingHorizonEstimator::make_node(const MeasurementFrame& frame) noexcept {
  NodeMeasurement node;
  if (frame.tractor_gps) {
    node.value.segment<2>(kResidualTractorX) << frame.tractor_gps->x_m, frame.tractor_gps->y_m;
    node.sqrt_weight.segment<2>(kResidualTractorX).setConstant(1.0 / fix_std_m(*frame.tractor_gps));
  }
  if (frame.trailer_gps) {
    node.value.segment<2>(kResidualTrailerX) << frame.trailer_gps->x_m, frame.trailer_gps->y_m;
    node.sqrt_weight.segment<2>(kResidualTrailerX).setConstant(1.0 / fix_std_m(*frame.trailer_gps));
  }
  const double s_held = 1.0 / settings_.held_steering_std_rad;
  if (frame.tractor_steering_rad) held_tractor_steering_rad_ = *frame.tractor_steering_rad;
  if (frame.trailer_steering_rad) held_trailer_steering_rad_ = *frame.trailer_steering_rad;
  node.value(kResidualTractorSteering) = held_tractor_steering_rad_;
  node.value(kResidualTrailerSteering) = held_trailer_steering_rad_;
  node.sqrt_weight(kResidualTractorSteering) = frame.tractor_steering_rad ? 1.0 / settings_.tractor_steering_std_rad : s_held;
  node.sqrt_weight(kResidualTrailerSteering) = frame.trailer_steering_rad ? 1.0 / settings_.trailer_steering_std_rad : s_held;
  if (frame.speed_mps) held_speed_mps_ = *frame.speed_mps;
  if (frame.hitch_angle_rad) held_hitch_angle_rad_ = *frame.hitch_angle_rad;
  node.speed_mps = held_speed_mps_;
  node.hitch_angle_rad = held_hitch_angle_rad_;
  return node;
}

// The standard deviation a fix is weighted by: the receiver's own when it is the larger (a
// degraded fix, RTK float or DGPS, is down-weighted instead of pulling the estimate about).
double MovingHorizonEstimator::fix_std_m(const PlanarFix& fix) const noexcept {
  return std::isfinite(fix.sigma_m) && fix.sigma_m > settings_.gps_std_m ? fix.sigma_m : settings_.gps_std_m;
}

// A fix is a jump when it is improbable under the predicted covariance and also far in metres
// (the second test keeps an overconfident covariance from rejecting good fixes).
void MovingHorizonEstimator::gate_fixes(MeasurementFrame& frame) noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  const NmheVector& newest = solver_.states()[n];
  NmheVector predicted;
  NmheModel::StateJacobian a;
  NmheModel::InputJacobian b;
  integrator_.step_with_sensitivities(newest, solver_.inputs()[n - 1], node_parameters(nodes_[n]), predicted, a, b);
  Covariance covariance = current_covariance_;
  propagate(a, b, nodes_[n], process_variance_, covariance);
  const double gate = settings_.outlier_gate_sigma * settings_.outlier_gate_sigma;
  auto is_jump = [&](const PlanarFix& fix, int first) {
    const double gps_variance = fix_std_m(fix) * fix_std_m(fix);
    const Eigen::Vector2d innovation(fix.x_m - predicted(first), fix.y_m - predicted(first + 1));
    const Eigen::Matrix2d spread = covariance.block<2, 2>(first, first) + gps_variance * Eigen::Matrix2d::Identity();
    const double mahalanobis2 = innovation.dot(spread.ldlt().solve(innovation));
    return !(mahalanobis2 <= gate) && innovation.norm() > settings_.outlier_min_jump_m;
  };
  RejectionCounts& counts = estimate_.rejected_this_frame;
  if (frame.tractor_gps && is_jump(*frame.tractor_gps, kTractorX)) {
    frame.tractor_gps.reset();
    ++counts.gps_outlier;
  }
  if (frame.trailer_gps && is_jump(*frame.trailer_gps, kTrailerX)) {
    frame.trailer_gps.reset();
    ++counts.gps_outlier;
  }
}

void MovingHorizonEstimator::load_window() noexcept {
  const int n = settings_.horizon;
  for (int k = 0; k <= n; ++k) {
    const NodeMeasurement& node = nodes_[static_cast<std::size_t>(k)];
    solver_.set_parameters(k, node_parameters(node));
    const NodeVector reference = node.sqrt_weight.cwiseProduct(node.value);
    if (k < n) {
      solver_.set_stage_reference(k, reference);
    } else {
      solver_.set_terminal_reference(reference.head<kPositionResiduals>());
    }
  }
  // The arrival cost weighs x_0's deviation from the prior by the inverse of the smoothed EKF
  // covariance, once that covariance is checked usable (sdd.md, "Arrival cost").
  Covariance weight;
  if (!prior_mean_.allFinite() || !prior_weight(weight)) {
    reset_prior();
    if (!prior_weight(weight)) weight = prior_covariance_.diagonal().cwiseMax(1e-12).cwiseInverse().asDiagonal();
  }
  solver_.set_full_prior(prior_mean_, weight);
}

bool MovingHorizonEstimator::prior_weight(Covariance& weight) const noexcept {
  if (!prior_covariance_.allFinite()) return false;
  const double scale = prior_covariance_.diagonal().cwiseAbs().maxCoeff();
  const double asymmetry = (prior_covariance_ - prior_covariance_.transpose()).cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || asymmetry > 1e-9 * scale) return false;
  const Eigen::LLT<Covariance> llt(prior_covariance_);
  if (llt.info() != Eigen::Success) return false;
  // Positive definite in floating point, not only in exact arithmetic: every pivot clear of
  // the round-off of the largest variance (below it the inverse is noise).
  const auto pivots = llt.matrixLLT().diagonal().array();
  if (!((pivots * pivots).minCoeff() > 1e-14 * scale)) return false;
  weight = llt.solve(Covariance::Identity());
  weight = 0.5 * (weight + weight.transpose()).eval();
  return weight.allFinite();
}

// The start covariance around the last finite estimate: what the window knew at its start.
void MovingHorizonEstimator::reset_prior() noexcept {
  if (!prior_mean_.allFinite()) {
    const NmheVector& first = solver_.states()[0];
    prior_mean_ = first.allFinite() ? first : to_window(estimate_.state);
  }
  NmheVector std_dev;
  const double g = settings_.gps_std_m;
  const double yaw = settings_.initial_yaw_std_rad;
  std_dev << g, g, yaw, g, g, yaw, NmheVector::Constant(settings_.initial_slip_std).tail<3>();
  prior_covariance_ = to_window_covariance(prior_mean_, std_dev);
  estimate_.prior_reset = true;
  ++estimate_.prior_resets;
}

bool MovingHorizonEstimator::start_window(const NmheVector& state, const Covariance& covariance,
                                          const MeasurementFrame& frame, double time_s) noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  // The window begins as a fictive standstill at the start pose: no fixes, v = 0, so every
  // node equals the start and real nodes replace the fictive ones tick by tick.
  const NodeMeasurement newest = make_node(frame);
  for (std::size_t k = 0; k < n; ++k) {
    nodes_[k] = newest;
    nodes_[k].sqrt_weight.head<kPositionResiduals>().setZero();
    nodes_[k].speed_mps = 0.0;
  }
  nodes_[n] = newest;
  prior_mean_ = state;
  prior_covariance_ = covariance;
  load_window();
  const NmheModel::Input steering(held_tractor_steering_rad_, held_trailer_steering_rad_);
  if (solver_.initialize(state, steering) != ocp::SolveStatus::kSuccess) return false;
  current_covariance_ = prior_covariance_;  // as load_window checked it (or reset it)
  update_with_fixes(nodes_[n], current_covariance_);
  initialized_ = true;
  large_step_ticks_ = 0;
  if (frame.tractor_gps) {
    have_tractor_fix_ = true;
    last_tractor_fix_s_ = time_s;
  }
  if (frame.trailer_gps) {
    have_trailer_fix_ = true;
    last_trailer_fix_s_ = time_s;
  }
  estimate_.qp_status = ocp::SolveStatus::kSuccess;
  estimate_.step_norm = 0.0;
  estimate_.qp_iterations = 0;
  return true;
}

bool MovingHorizonEstimator::initialize(const NmheVector& state, const NmheVector& std_dev, double time_s,
                                        const MeasurementFrame& at_start) noexcept {
  if (!state.allFinite() || !std_dev.allFinite() || (std_dev.array() <= 0.0).any() || !std::isfinite(time_s)) {
    return false;
  }
  RejectionCounts counts;
  estimate_.prior_reset = false;
  const MeasurementFrame screened = screen_measurements(at_start, settings_, counts);
  const NmheVector window_state = to_window(state);
  if (!start_window(window_state, to_window_covariance(window_state, std_dev), screened, time_s)) {
    return false;
  }
  have_time_ = true;
  last_time_s_ = time_s;
  estimate_.rejected_this_frame = counts;
  publish(time_s);
  return true;
}

bool MovingHorizonEstimator::initialize(const NmheVector& state, const Covariance& covariance, double time_s,
                                        const MeasurementFrame& at_start) noexcept {
  if (!state.allFinite() || !std::isfinite(time_s)) return false;
  RejectionCounts counts;
  estimate_.prior_reset = false;
  const MeasurementFrame screened = screen_measurements(at_start, settings_, counts);
  const NmheVector window_state = to_window(state);
  // Slips as slips to logits: the covariance scaled by the inverse of the logit's derivative.
  NmheVector to_logit = NmheVector::Ones();
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) {
    to_logit(i) = 1.0 / std::max(model_.slip_map().derivative(window_state(i)), 1e-6);
  }
  const Covariance window_covariance = to_logit.asDiagonal() * covariance * to_logit.asDiagonal();
  // load_window checks it and restarts it from the start covariance when it is not usable.
  if (!start_window(window_state, window_covariance, screened, time_s)) return false;
  have_time_ = true;
  last_time_s_ = time_s;
  estimate_.rejected_this_frame = counts;
  publish(time_s);
  return true;
}

const Estimate& MovingHorizonEstimator::update(const MeasurementFrame& frame, double time_s) noexcept {
  estimate_.rejected_this_frame = {};
  estimate_.prior_reset = false;
  RejectionCounts& counts = estimate_.rejected_this_frame;
  if (!std::isfinite(time_s) || (have_time_ && time_s <= last_time_s_)) {
    ++counts.bad_time;
    ++estimate_.rejected_total.bad_time;
    estimate_.measurement_rejected = true;
    estimate_.gps_outlier_rejected = false;
    estimate_.status = NmheStatus::kRejectedFrame;
    return estimate_;
  }
  const double gap_s = have_time_ ? time_s - last_time_s_ : 0.0;
  have_time_ = true;
  last_time_s_ = time_s;
  MeasurementFrame screened = screen_measurements(frame, settings_, counts);

  if (!initialized_) {
    bool started = false;
    if (screened.tractor_gps && screened.trailer_gps) {
      const double dx = screened.tractor_gps->x_m - screened.trailer_gps->x_m;
      const double dy = screened.tractor_gps->y_m - screened.trailer_gps->y_m;
      // The trailer antenna trails the tractor's: their vector is the first guess of both yaws.
      if (std::hypot(dx, dy) > 0.5) {
        const double yaw = std::atan2(dy, dx);
        NmheVector state;
        state << screened.tractor_gps->x_m, screened.tractor_gps->y_m, yaw, screened.trailer_gps->x_m,
            screened.trailer_gps->y_m, yaw, NmheVector::Constant(settings_.initial_slip).tail<3>();
        NmheVector std_dev;
        const double g = settings_.gps_std_m;
        const double yaw_std = settings_.initial_yaw_std_rad;
        std_dev << g, g, yaw_std, g, g, yaw_std, NmheVector::Constant(settings_.initial_slip_std).tail<3>();
        const NmheVector window_state = to_window(state);
        started = start_window(window_state, to_window_covariance(window_state, std_dev), screened, time_s);
      }
    }
    if (!started) {
      make_node(screened);  // keep the latest exogenous and steering samples for the start
      estimate_.status = NmheStatus::kInitializing;
      estimate_.time_s = time_s;
      estimate_.measurement_rejected = counts.total() > 0;
      estimate_.gps_outlier_rejected = false;
      estimate_.rejected_total.non_finite += counts.non_finite;
      estimate_.rejected_total.out_of_range += counts.out_of_range;
      return estimate_;
    }
    publish(time_s);
    return estimate_;
  }

  // Updates that never came (an overrun of this estimator skipped them): each missed interval is
  // a node without measurements, predicted on the held signals as through a GPS dropout, so
  // the window stays on the clock and the next fixes are gated against where the vehicle is.
  const double missed = std::floor(gap_s / settings_.interval_s + 0.5) - 1.0;
  const int catch_up = missed >= 1.0 ? static_cast<int>(std::min(missed, static_cast<double>(kMaxCatchUpNodes))) : 0;
  for (int k = 0; k < catch_up; ++k) advance(MeasurementFrame{});
  gate_fixes(screened);
  if (screened.tractor_gps) {
    have_tractor_fix_ = true;
    last_tractor_fix_s_ = time_s;
  }
  if (screened.trailer_gps) {
    have_trailer_fix_ = true;
    last_trailer_fix_s_ = time_s;
  }
  advance(screened);
  publish(time_s);
  return estimate_;
}

void MovingHorizonEstimator::advance(const MeasurementFrame& screened) noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  for (std::size_t k = 0; k < n; ++k) nodes_[k] = nodes_[k + 1];
  nodes_[n] = make_node(screened);
  load_window();

  update_logit_process_variance(solver_.states()[n]);
  const ocp::SqpResult<NmheModel::kInputs> result = solver_.solve_sqp_free(rti_);
  estimate_.qp_status = result.status;
  estimate_.step_norm = result.step_norm;
  estimate_.qp_iterations = solver_.last_qp_solution().iterations;
  const bool qp_failed = result.status == ocp::SolveStatus::kNonFiniteInput ||
                         result.status == ocp::SolveStatus::kNonFiniteResult ||
                         result.status == ocp::SolveStatus::kInfeasible;
  if (result.status != ocp::SolveStatus::kNonFiniteInput) {
    Covariance next_prior;
    window_covariance(solver_.last_qp(), nodes_, prior_covariance_, process_variance_, next_prior,
                      current_covariance_);
    prior_covariance_ = next_prior;
  }
  prior_mean_ = solver_.states()[1];  // the smoothed estimate of the next window's first node
  // The slips' logits stay where the measurements can still move them (max_abs_slip_logit).
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) {
    prior_mean_(i) = std::clamp(prior_mean_(i), -settings_.max_abs_slip_logit, settings_.max_abs_slip_logit);
  }
  if (qp_failed || !prior_mean_.allFinite() || !prior_covariance_.allFinite()) {
    // A failed QP (a singular KKT system, non-finite data) leaves nothing to smooth from.
    if (!prior_mean_.allFinite()) prior_mean_ = to_window(estimate_.state);
    reset_prior();
  }
  large_step_ticks_ = result.step_norm > settings_.divergence_step ? large_step_ticks_ + 1 : 0;
}

void MovingHorizonEstimator::publish(double time_s) noexcept {
  const auto n = static_cast<std::size_t>(settings_.horizon);
  Estimate& e = estimate_;
  RejectionCounts& counts = e.rejected_this_frame;
  e.rejected_total.non_finite += counts.non_finite;
  e.rejected_total.out_of_range += counts.out_of_range;
  e.rejected_total.gps_outlier += counts.gps_outlier;
  e.measurement_rejected = counts.total() > 0;
  e.gps_outlier_rejected = counts.gps_outlier > 0;
  e.time_s = time_s;

  const NmheVector& newest = solver_.states()[n];
  NmheVector state = newest;
  NmheVector to_slip = NmheVector::Ones();  // d state / d window state, diagonal
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) {
    state(i) = model_.slip_map().slip(newest(i));
    to_slip(i) = model_.slip_map().derivative(newest(i));
  }
  e.covariance = to_slip.asDiagonal() * current_covariance_ * to_slip.asDiagonal();
  e.std_dev = e.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  e.state = state;
  // Bounds of the estimate: slips (held by construction, checked all the same), and the
  // bodies' separation and relative yaw that the drawbar allows.
  const double separation_m = std::hypot(state(kTractorX) - state(kTrailerX), state(kTractorY) - state(kTrailerY));
  const double yaw_difference_rad = std::remainder(state(kTractorYaw) - state(kTrailerYaw), 2.0 * std::numbers::pi);
  bool outside = !(separation_m >= settings_.min_body_separation_m && separation_m <= settings_.max_body_separation_m) ||
                 !(std::abs(yaw_difference_rad) <= settings_.max_abs_yaw_difference_rad);
  for (int i = kLongitudinalSlip; i <= kTrailerSideSlip; ++i) {
    outside = outside || !(state(i) >= settings_.slip_min && state(i) <= settings_.slip_max);
  }
  e.tractor_position_drms_m = drms(current_covariance_, kTractorX);
  e.trailer_position_drms_m = drms(current_covariance_, kTrailerX);
  e.speed_mps = held_speed_mps_;
  e.hitch_angle_rad = held_hitch_angle_rad_;
  const NmheModel::Input& steering = solver_.inputs()[n - 1];
  e.tractor_steering_rad = steering(0);
  e.trailer_steering_rad = steering(1);
  e.tractor_fix_age_s = have_tractor_fix_ ? time_s - last_tractor_fix_s_ : std::numeric_limits<double>::infinity();
  e.trailer_fix_age_s = have_trailer_fix_ ? time_s - last_trailer_fix_s_ : std::numeric_limits<double>::infinity();
  e.dead_reckoning = !(e.tractor_fix_age_s < settings_.dead_reckoning_after_s) ||
                     !(e.trailer_fix_age_s < settings_.dead_reckoning_after_s);
  // While predicting without an antenna's fixes its uncertainty grows with the distance driven
  // (position_uncertainty.hpp), whatever the window covariance says.
  const double step_m = std::abs(held_speed_mps_) * state(kLongitudinalSlip) * std::max(time_s - published_time_s_, 0.0);
  published_time_s_ = time_s;
  e.tractor_position_drms_m = reported_drms(dead_reckoning_[0], !(e.tractor_fix_age_s > 0.0), e.tractor_position_drms_m,
                                            e.std_dev(kTractorYaw), step_m, dead_reckoning_errors_);
  e.trailer_position_drms_m = reported_drms(dead_reckoning_[1], !(e.trailer_fix_age_s > 0.0), e.trailer_position_drms_m,
                                            e.std_dev(kTrailerYaw), step_m, dead_reckoning_errors_);
  double max_steering = 0.0;
  for (const NmheModel::Input& u : solver_.inputs()) max_steering = std::max(max_steering, std::abs(u(0)));
  e.kappa_excited = max_steering >= settings_.kappa_excitation_rad;

  const bool solver_failed = e.qp_status == ocp::SolveStatus::kNonFiniteInput ||
                             e.qp_status == ocp::SolveStatus::kNonFiniteResult ||
                             e.qp_status == ocp::SolveStatus::kInfeasible || !newest.allFinite() ||
                             !current_covariance_.allFinite();
  if (solver_failed) {
    e.status = NmheStatus::kSolverFailed;
  } else if (large_step_ticks_ >= settings_.divergence_ticks) {
    e.status = NmheStatus::kNotConverging;
  } else if (outside) {
    e.status = NmheStatus::kBoundViolation;
  } else {
    e.status = NmheStatus::kOk;
  }
}

}  // namespace hitch::nmhe
