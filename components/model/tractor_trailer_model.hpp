#pragma once
// The kinematic tractor-trailer model with slip, paper eq. (1), and its analytic Jacobians.
//   states x = (x_t, y_t, theta, x_i, y_i, psi), inputs u = (delta_t, delta_i),
//   parameters p = (v, beta, mu, kappa, eta) (layout in vehicle_parameters.hpp).
// Every model view (this one and those in subsystem_models.hpp) offers the same interface,
// which the RK4 integrator (components/ocp/rk4.hpp) is generic over:
//   kStates, kInputs, kParameters, the State/Input/Parameters/...Jacobian types,
//   State flow(x, u, p) const, and linearize(x, u, p, f, f_x, f_u, f_p) const.
// Optionally (rk4.hpp uses it when present) a Frozen type with freeze(u, p), flow(x, frozen)
// and linearize(x, frozen, ...): the input-only terms evaluated once per interval; and
// body_rates(x, u, p): the bodies' constant speeds and yaw rates, for the closed-form RK4.
#include <Eigen/Core>

#include "components/model/subsystem_kinematics.hpp"

namespace hitch::model {

class TractorTrailerModel {
 public:
  static constexpr int kStates = 6;
  static constexpr int kInputs = 2;
  static constexpr int kParameters = kCommonParameters;
  using State = Eigen::Matrix<double, kStates, 1>;
  using Input = Eigen::Matrix<double, kInputs, 1>;
  using Parameters = Eigen::Matrix<double, kParameters, 1>;
  using StateJacobian = Eigen::Matrix<double, kStates, kStates>;
  using InputJacobian = Eigen::Matrix<double, kStates, kInputs>;
  using ParameterJacobian = Eigen::Matrix<double, kStates, kParameters>;

  TractorTrailerModel() = default;
  explicit TractorTrailerModel(const VehicleGeometry& geometry) : geometry_(geometry) {}
  const VehicleGeometry& geometry() const noexcept { return geometry_; }

  // The terms constant over an integration interval (inputs and parameters only); see
  // subsystem_kinematics.hpp.
  struct Frozen {
    TractorTerms tractor;
    TrailerTerms trailer;
  };
  Frozen freeze(const Input& u, const Parameters& p) const noexcept {
    return {tractor_terms(geometry_, u(0), p), trailer_terms(geometry_, u(0), u(1), p)};
  }

  State flow(const State& x, const Frozen& frozen) const noexcept {
    // Fixed-size halves rather than a comma initializer: its run-time sized blocks trip
    // g++ 12's -Warray-bounds on AVX builds.
    State f;
    f.head<3>() = tractor_flow(frozen.tractor, x.head<3>());
    f.tail<3>() = trailer_flow(frozen.trailer, x.tail<3>());
    return f;
  }
  State flow(const State& x, const Input& u, const Parameters& p) const noexcept { return flow(x, freeze(u, p)); }

  void linearize(const State& x, const Frozen& frozen, State& f, StateJacobian& f_x, InputJacobian& f_u,
                 ParameterJacobian& f_p) const noexcept {
    BodyRates tractor;
    BodyRates trailer;
    tractor_rates(frozen.tractor, x.head<3>(), tractor);
    trailer_rates(frozen.trailer, x.tail<3>(), trailer);
    f << tractor.f, trailer.f;
    f_x.setZero();
    f_x.topLeftCorner<3, 3>() = tractor.f_x;
    f_x.bottomRightCorner<3, 3>() = trailer.f_x;
    f_u << tractor.f_tractor_steer, tractor.f_trailer_steer, trailer.f_tractor_steer,
        trailer.f_trailer_steer;
    f_p << tractor.f_p, trailer.f_p;
  }
  void linearize(const State& x, const Input& u, const Parameters& p, State& f, StateJacobian& f_x,
                 InputJacobian& f_u, ParameterJacobian& f_p) const noexcept {
    linearize(x, freeze(u, p), f, f_x, f_u, f_p);
  }

  // Both bodies at constant speed and yaw rate over an interval (the closed-form RK4).
  using Body = ConstantRateBody<kStates, kInputs, kParameters>;
  std::array<Body, 2> body_rates(const State&, const Input& u, const Parameters& p) const noexcept {
    const Frozen frozen = freeze(u, p);
    const SteerSlot tractor_steer{SteerSlot::kInput, 0}, trailer_steer{SteerSlot::kInput, 1};
    return {constant_rate_body<kStates, kInputs, kParameters>(0, tractor_motion(frozen.tractor), tractor_steer,
                                                              trailer_steer),
            constant_rate_body<kStates, kInputs, kParameters>(3, trailer_motion(frozen.trailer), tractor_steer,
                                                              trailer_steer)};
  }

 private:
  VehicleGeometry geometry_{};
};

}  // namespace hitch::model
