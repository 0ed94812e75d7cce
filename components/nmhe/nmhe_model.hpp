#pragma once
// The estimator's view of paper eq. (1), augmented as in eq. (11): the six kinematic states
// plus the slips mu, kappa, eta as constant states (a random walk only in the arrival cost),
// each carried as a logit z with slip = lo + (hi - lo) / (1 + exp(-z)), so that the bounds of
// eq. (12) hold by construction and the QP has no inequalities (one IPM iteration instead of
// about fifteen; sdd.md, NMHE-003),
// the steering angles as estimated inputs with measurement residuals (V_u), and the measured
// v and beta as exogenous signals per node. The parameter vector also carries each node's
// measurement weights, so that a missing measurement drops its residual at its own node (the
// OCP solver's stage weight is one diagonal for every node; see sdd.md).
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>

#include "components/model/tractor_trailer_model.hpp"

namespace hitch::nmhe {

enum NmheStateIndex : int {
  kTractorX = 0,
  kTractorY = 1,
  kTractorYaw = 2,
  kTrailerX = 3,
  kTrailerY = 4,
  kTrailerYaw = 5,
  kLongitudinalSlip = 6,  // mu (as a logit in the window, as a slip in Estimate)
  kTractorSideSlip = 7,   // kappa
  kTrailerSideSlip = 8,   // eta
};

// The bounded map of the slips and its derivative.
struct SlipMap {
  double lower = model::kSlipMin;
  double upper = model::kSlipMax;

  double slip(double logit) const noexcept { return lower + (upper - lower) / (1.0 + std::exp(-logit)); }
  double derivative(double logit) const noexcept {
    const double s = 1.0 / (1.0 + std::exp(-logit));
    return (upper - lower) * s * (1.0 - s);
  }
  // The logit of a slip strictly inside the bounds (clamped 1e-9 inside them).
  double logit(double slip_value) const noexcept {
    const double margin = 1e-9 * (upper - lower);
    const double s = (std::clamp(slip_value, lower + margin, upper - margin) - lower) / (upper - lower);
    return std::log(s / (1.0 - s));
  }
};

// Residuals of one node, in this order; the first four are also the terminal residuals.
enum NmheResidualIndex : int {
  kResidualTractorX = 0,
  kResidualTractorY = 1,
  kResidualTrailerX = 2,
  kResidualTrailerY = 3,
  kResidualTractorSteering = 4,
  kResidualTrailerSteering = 5,
};
inline constexpr int kNodeResiduals = 6;
inline constexpr int kPositionResiduals = 4;

enum NmheParameterIndex : int {
  kNodeSpeed = 0,        // v [m/s], measured (held between samples)
  kNodeHitchAngle = 1,   // beta [rad], measured (held between samples)
  kNodeSqrtWeight = 2,   // first of kNodeResiduals square roots of the residual weights (1/sigma, 0 = missing)
};

class NmheModel {
 public:
  static constexpr int kStates = 9;
  static constexpr int kInputs = 2;
  static constexpr int kParameters = kNodeSqrtWeight + kNodeResiduals;
  using State = Eigen::Matrix<double, kStates, 1>;
  using Input = Eigen::Matrix<double, kInputs, 1>;
  using Parameters = Eigen::Matrix<double, kParameters, 1>;
  using StateJacobian = Eigen::Matrix<double, kStates, kStates>;
  using InputJacobian = Eigen::Matrix<double, kStates, kInputs>;
  using ParameterJacobian = Eigen::Matrix<double, kStates, kParameters>;

  NmheModel() = default;
  NmheModel(const model::VehicleGeometry& geometry, const SlipMap& slips) : base_(geometry), slips_(slips) {}
  const SlipMap& slip_map() const noexcept { return slips_; }
  const model::VehicleGeometry& geometry() const noexcept { return base_.geometry(); }

  State flow(const State& x, const Input& u, const Parameters& p) const noexcept {
    State f;
    StateJacobian f_x;
    InputJacobian f_u;
    ParameterJacobian f_p;
    linearize(x, u, p, f, f_x, f_u, f_p);
    return f;
  }

  void linearize(const State& x, const Input& u, const Parameters& p, State& f, StateJacobian& f_x,
                 InputJacobian& f_u, ParameterJacobian& f_p) const noexcept {
    using Base = model::TractorTrailerModel;
    Base::Parameters base_p;
    base_p << p(kNodeSpeed), p(kNodeHitchAngle), slips_.slip(x(kLongitudinalSlip)), slips_.slip(x(kTractorSideSlip)),
        slips_.slip(x(kTrailerSideSlip));
    const Eigen::Vector3d slip_derivative(slips_.derivative(x(kLongitudinalSlip)),
                                          slips_.derivative(x(kTractorSideSlip)),
                                          slips_.derivative(x(kTrailerSideSlip)));
    Base::State base_f;
    Base::StateJacobian base_f_x;
    Base::InputJacobian base_f_u;
    Base::ParameterJacobian base_f_p;
    base_.linearize(x.head<6>(), u, base_p, base_f, base_f_x, base_f_u, base_f_p);
    for (int i = 0; i < 6; ++i) f(i) = base_f(i);
    f.tail<3>().setZero();  // slips are constant over the window
    f_x.setZero();
    f_x.topLeftCorner<6, 6>() = base_f_x;
    f_x.topRightCorner<6, 3>() = base_f_p.rightCols<3>() * slip_derivative.asDiagonal();
    f_u.setZero();
    f_u.topRows<6>() = base_f_u;
    f_p.setZero();
    f_p.topLeftCorner<6, 2>() = base_f_p.leftCols<2>();
  }

  // Both bodies at constant speed and yaw rate over an interval, for the closed-form RK4
  // (components/ocp/rk4.hpp): in eq. (1) the rates depend on the slips, the steering angles, v
  // and beta only, all constant over an interval.
  using Body = model::ConstantRateBody<kStates, kInputs, kParameters>;
  std::array<Body, 2> body_rates(const State& x, const Input& u, const Parameters& p) const noexcept {
    model::CommonParameters base_p;
    base_p << p(kNodeSpeed), p(kNodeHitchAngle), slips_.slip(x(kLongitudinalSlip)), slips_.slip(x(kTractorSideSlip)),
        slips_.slip(x(kTrailerSideSlip));
    const Eigen::Vector3d slip_derivative(slips_.derivative(x(kLongitudinalSlip)),
                                          slips_.derivative(x(kTractorSideSlip)),
                                          slips_.derivative(x(kTrailerSideSlip)));
    const auto frozen = base_.freeze(u, base_p);
    return {body(kTractorX, model::tractor_motion(frozen.tractor), slip_derivative),
            body(kTrailerX, model::trailer_motion(frozen.trailer), slip_derivative)};
  }

 private:
  // The slips enter as logit states (chain rule through the slip map); v and beta as parameters.
  static Body body(int first_state, const model::BodyMotion& m, const Eigen::Vector3d& slip_derivative) noexcept {
    Body b;
    b.first_state = first_state;
    b.speed = m.speed;
    b.yaw_rate = m.yaw_rate;
    for (int j = 0; j < 3; ++j) {
      b.d_x(0, kLongitudinalSlip + j) = m.speed_p(model::kLongitudinalSlip + j) * slip_derivative(j);
      b.d_x(1, kLongitudinalSlip + j) = m.rate_p(model::kLongitudinalSlip + j) * slip_derivative(j);
    }
    b.d_u.row(1) = m.rate_steer.transpose();
    b.d_p(0, kNodeSpeed) = m.speed_p(model::kSpeed);
    b.d_p(0, kNodeHitchAngle) = m.speed_p(model::kHitchAngle);
    b.d_p(1, kNodeSpeed) = m.rate_p(model::kSpeed);
    b.d_p(1, kNodeHitchAngle) = m.rate_p(model::kHitchAngle);
    return b;
  }

  model::TractorTrailerModel base_{};
  SlipMap slips_{};
};

// The NLS problem of paper eq. (11) for components/ocp: residual r = s .* (h(x, u) - y_m),
// written as output s .* h(x, u) against the reference s .* y_m, with unit stage weight.
struct NmheProblem {
  using Model = NmheModel;
  static constexpr int kStageOutputs = kNodeResiduals;
  static constexpr int kTerminalOutputs = kPositionResiduals;

  static void stage_output(const Model::State& x, const Model::Input& u, const Model::Parameters& p,
                           Eigen::Matrix<double, kStageOutputs, 1>& y,
                           Eigen::Matrix<double, kStageOutputs, Model::kStates>& y_x,
                           Eigen::Matrix<double, kStageOutputs, Model::kInputs>& y_u) noexcept {
    const auto s = p.segment<kNodeResiduals>(kNodeSqrtWeight);
    y << s(0) * x(kTractorX), s(1) * x(kTractorY), s(2) * x(kTrailerX), s(3) * x(kTrailerY), s(4) * u(0),
        s(5) * u(1);
    y_x.setZero();
    y_x(kResidualTractorX, kTractorX) = s(0);
    y_x(kResidualTractorY, kTractorY) = s(1);
    y_x(kResidualTrailerX, kTrailerX) = s(2);
    y_x(kResidualTrailerY, kTrailerY) = s(3);
    y_u.setZero();
    y_u(kResidualTractorSteering, 0) = s(4);
    y_u(kResidualTrailerSteering, 1) = s(5);
  }

  static void terminal_output(const Model::State& x, const Model::Parameters& p,
                              Eigen::Matrix<double, kTerminalOutputs, 1>& y,
                              Eigen::Matrix<double, kTerminalOutputs, Model::kStates>& y_x) noexcept {
    const auto s = p.segment<kNodeResiduals>(kNodeSqrtWeight);
    y << s(0) * x(kTractorX), s(1) * x(kTractorY), s(2) * x(kTrailerX), s(3) * x(kTrailerY);
    y_x.setZero();
    y_x(kResidualTractorX, kTractorX) = s(0);
    y_x(kResidualTractorY, kTractorY) = s(1);
    y_x(kResidualTrailerX, kTrailerX) = s(2);
    y_x(kResidualTrailerY, kTrailerY) = s(3);
  }
};

}  // namespace hitch::nmhe
