#pragma once
// The paper's nonlinear moving-horizon estimator (eq. 11), solved by one real-time iteration
// of components/ocp per tick: the six states and the slips mu, kappa, eta from both GPS
// positions, v, delta_t, delta_i and beta, with the arrival cost from a smoothed EKF update.
//
// Call update() once per interval_s (20 Hz by default) with whatever arrived since the last
// tick; a missing measurement drops its residuals at its node, so without fixes the estimate
// dead-reckons on v, beta and the steering and its position uncertainty grows. Everything is
// sized in create(); update() never allocates, never throws and always reports a status.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "components/nmhe/nmhe_model.hpp"
#include "components/nmhe/nmhe_settings.hpp"
#include "components/nmhe/nmhe_types.hpp"
#include "components/nmhe/position_uncertainty.hpp"
#include "components/nmhe/window_covariance.hpp"
#include "components/ocp/ocp_solver.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::nmhe {

class MovingHorizonEstimator {
 public:
  using Solver = ocp::OcpSolver<NmheProblem>;

  // nullptr and `error` ("NmheSettings: " and validate's message) if validate(settings) fails.
  static std::unique_ptr<MovingHorizonEstimator> create(const NmheSettings& settings,
                                                        const model::VehicleGeometry& geometry, std::string& error);
  // The QP backend keeps the address of its QP: the estimator is neither copied nor moved.
  MovingHorizonEstimator(const MovingHorizonEstimator&) = delete;
  MovingHorizonEstimator& operator=(const MovingHorizonEstimator&) = delete;

  // Starts the window at `state` (slips as slips, as in Estimate) with the given standard
  // deviations instead of waiting for the first fixes (a restart from a known pose). The
  // measurements of `at_start` (screened) become the newest node, and its fixes start the fix
  // ages. False, and nothing changed, on non-finite or non-positive input.
  bool initialize(const NmheVector& state, const NmheVector& std_dev, double time_s,
                  const MeasurementFrame& at_start = {}) noexcept;
  // The same from a full covariance of states and slips (slips as slips, as Estimate::covariance
  // reports it: a restart from a saved or another estimator's estimate). A covariance that is
  // not finite, symmetric and positive definite in floating point is not used: the window starts
  // from the start covariance around `state` and the estimate reports the reset (prior_reset).
  // False, and nothing changed, on a non-finite state or time.
  bool initialize(const NmheVector& state, const Covariance& covariance, double time_s,
                  const MeasurementFrame& at_start = {}) noexcept;

  const Estimate& update(const MeasurementFrame& frame, double time_s) noexcept;

  const Estimate& estimate() const noexcept { return estimate_; }
  const NmheSettings& settings() const noexcept { return settings_; }
  bool initialized() const noexcept { return initialized_; }
  // The window's trajectory (oldest node first, slips as logits), for inspection and tests.
  std::span<const NmheVector> window_states() const noexcept { return solver_.states(); }
  const Solver& solver() const noexcept { return solver_; }

 private:
  MovingHorizonEstimator(const NmheSettings& settings, const model::VehicleGeometry& geometry);
  // Missed intervals predicted in one update at most (4 s at 20 Hz; the supervisor stops an
  // estimator late for longer than 3 s).
  static constexpr int kMaxCatchUpNodes = 80;
  // The window one interval on: the frame's node in, one RTI iteration, the arrival cost on.
  void advance(const MeasurementFrame& screened) noexcept;
  double fix_std_m(const PlanarFix& fix) const noexcept;
  NodeMeasurement make_node(const MeasurementFrame& frame) noexcept;
  void gate_fixes(MeasurementFrame& frame) noexcept;
  bool start_window(const NmheVector& state, const Covariance& covariance, const MeasurementFrame& frame,
                    double time_s) noexcept;
  void load_window() noexcept;
  // The arrival cost's weight, the inverse of prior_covariance_ (symmetrised); false when that
  // covariance is not finite and symmetric positive definite in floating point.
  bool prior_weight(Covariance& weight) const noexcept;
  void reset_prior() noexcept;
  void publish(double time_s) noexcept;
  void update_logit_process_variance(const NmheVector& window_state) noexcept;
  NmheVector to_window(const NmheVector& state) const noexcept;
  Covariance to_window_covariance(const NmheVector& window_state, const NmheVector& std_dev) const noexcept;

  NmheSettings settings_;
  NmheModel model_;
  ocp::Rk4Integrator<NmheModel> integrator_;
  Solver solver_;
  ocp::SqpSettings rti_;
  std::vector<NodeMeasurement> nodes_;  // k = 0..N, oldest first
  NmheVector prior_mean_ = NmheVector::Zero();
  Covariance prior_covariance_ = Covariance::Identity();
  Covariance current_covariance_ = Covariance::Identity();
  NmheVector process_variance_ = NmheVector::Zero();  // per interval
  double held_speed_mps_ = 0.0;
  std::array<PositionUncertainty, 2> dead_reckoning_{};  // tractor, trailer antenna
  DeadReckoningErrors dead_reckoning_errors_{};
  double published_time_s_ = 0.0;
  double held_hitch_angle_rad_ = 0.0;
  double held_tractor_steering_rad_ = 0.0;
  double held_trailer_steering_rad_ = 0.0;
  double last_time_s_ = 0.0;
  double last_tractor_fix_s_ = 0.0;
  double last_trailer_fix_s_ = 0.0;
  bool have_time_ = false;
  bool have_tractor_fix_ = false;
  bool have_trailer_fix_ = false;
  bool initialized_ = false;
  int large_step_ticks_ = 0;
  Estimate estimate_;
};

}  // namespace hitch::nmhe
