#pragma once
// The subsystem views of paper eq. (1) that the distributed controllers need (section 3):
//   TractorModel:        f1(x1, u1), x1 = (x_t, y_t, theta), u1 = delta_t, p = (v, beta, mu, kappa, eta)
//   TrailerModel:        f2(x2, u1, u2), x2 = (x_i, y_i, psi), u2 = delta_i, and delta_t held as
//                        the exogenous p(kHeldInput) (the tractor's plan, or its measured steering)
//   TractorInputModel:   the whole system with u = delta_t only and delta_i held as p(kHeldInput)
//                        (the cooperative tractor controller, eq. 8, holds the trailer's plan u2*)
// Same interface as TractorTrailerModel (including the Frozen input terms and body_rates).
#include <Eigen/Core>

#include "components/model/subsystem_kinematics.hpp"

namespace hitch::model {

template <int NX, int NU, int NP>
struct ModelTypes {
  static constexpr int kStates = NX;
  static constexpr int kInputs = NU;
  static constexpr int kParameters = NP;
  using State = Eigen::Matrix<double, NX, 1>;
  using Input = Eigen::Matrix<double, NU, 1>;
  using Parameters = Eigen::Matrix<double, NP, 1>;
  using StateJacobian = Eigen::Matrix<double, NX, NX>;
  using InputJacobian = Eigen::Matrix<double, NX, NU>;
  using ParameterJacobian = Eigen::Matrix<double, NX, NP>;
};

class TractorModel : public ModelTypes<3, 1, kCommonParameters> {
 public:
  TractorModel() = default;
  explicit TractorModel(const VehicleGeometry& geometry) : geometry_(geometry) {}
  const VehicleGeometry& geometry() const noexcept { return geometry_; }

  using Frozen = TractorTerms;
  Frozen freeze(const Input& u, const Parameters& p) const noexcept { return tractor_terms(geometry_, u(0), p); }
  State flow(const State& x, const Frozen& frozen) const noexcept { return tractor_flow(frozen, x); }
  State flow(const State& x, const Input& u, const Parameters& p) const noexcept { return flow(x, freeze(u, p)); }
  void linearize(const State& x, const Frozen& frozen, State& f, StateJacobian& f_x, InputJacobian& f_u,
                 ParameterJacobian& f_p) const noexcept {
    BodyRates rates;
    tractor_rates(frozen, x, rates);
    f = rates.f;
    f_x = rates.f_x;
    f_u = rates.f_tractor_steer;
    f_p = rates.f_p;
  }
  void linearize(const State& x, const Input& u, const Parameters& p, State& f, StateJacobian& f_x,
                 InputJacobian& f_u, ParameterJacobian& f_p) const noexcept {
    linearize(x, freeze(u, p), f, f_x, f_u, f_p);
  }

  std::array<ConstantRateBody<kStates, kInputs, kParameters>, 1> body_rates(const State&, const Input& u,
                                                                            const Parameters& p) const noexcept {
    return {constant_rate_body<kStates, kInputs, kParameters>(0, tractor_motion(freeze(u, p)),
                                                              {SteerSlot::kInput, 0}, {})};
  }

 private:
  VehicleGeometry geometry_{};
};

class TrailerModel : public ModelTypes<3, 1, kCommonParameters + 1> {
 public:
  TrailerModel() = default;
  explicit TrailerModel(const VehicleGeometry& geometry) : geometry_(geometry) {}
  const VehicleGeometry& geometry() const noexcept { return geometry_; }

  using Frozen = TrailerTerms;
  Frozen freeze(const Input& u, const Parameters& p) const noexcept {
    return trailer_terms(geometry_, p(kHeldInput), u(0), p.head<kCommonParameters>());
  }
  State flow(const State& x, const Frozen& frozen) const noexcept { return trailer_flow(frozen, x); }
  State flow(const State& x, const Input& u, const Parameters& p) const noexcept { return flow(x, freeze(u, p)); }
  void linearize(const State& x, const Frozen& frozen, State& f, StateJacobian& f_x, InputJacobian& f_u,
                 ParameterJacobian& f_p) const noexcept {
    BodyRates rates;
    trailer_rates(frozen, x, rates);
    f = rates.f;
    f_x = rates.f_x;
    f_u = rates.f_trailer_steer;
    f_p << rates.f_p, rates.f_tractor_steer;
  }
  void linearize(const State& x, const Input& u, const Parameters& p, State& f, StateJacobian& f_x,
                 InputJacobian& f_u, ParameterJacobian& f_p) const noexcept {
    linearize(x, freeze(u, p), f, f_x, f_u, f_p);
  }

  std::array<ConstantRateBody<kStates, kInputs, kParameters>, 1> body_rates(const State&, const Input& u,
                                                                            const Parameters& p) const noexcept {
    return {constant_rate_body<kStates, kInputs, kParameters>(0, trailer_motion(freeze(u, p)),
                                                              {SteerSlot::kParameter, kHeldInput},
                                                              {SteerSlot::kInput, 0})};
  }

 private:
  VehicleGeometry geometry_{};
};

class TractorInputModel : public ModelTypes<6, 1, kCommonParameters + 1> {
 public:
  TractorInputModel() = default;
  explicit TractorInputModel(const VehicleGeometry& geometry) : geometry_(geometry) {}
  const VehicleGeometry& geometry() const noexcept { return geometry_; }

  struct Frozen {
    TractorTerms tractor;
    TrailerTerms trailer;
  };
  Frozen freeze(const Input& u, const Parameters& p) const noexcept {
    const CommonParameters common = p.head<kCommonParameters>();
    return {tractor_terms(geometry_, u(0), common), trailer_terms(geometry_, u(0), p(kHeldInput), common)};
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
    f_u << tractor.f_tractor_steer, trailer.f_tractor_steer;
    f_p.topLeftCorner<3, kCommonParameters>() = tractor.f_p;
    f_p.bottomLeftCorner<3, kCommonParameters>() = trailer.f_p;
    f_p.col(kHeldInput) << tractor.f_trailer_steer, trailer.f_trailer_steer;
  }
  void linearize(const State& x, const Input& u, const Parameters& p, State& f, StateJacobian& f_x,
                 InputJacobian& f_u, ParameterJacobian& f_p) const noexcept {
    linearize(x, freeze(u, p), f, f_x, f_u, f_p);
  }

  std::array<ConstantRateBody<kStates, kInputs, kParameters>, 2> body_rates(const State&, const Input& u,
                                                                            const Parameters& p) const noexcept {
    const Frozen frozen = freeze(u, p);
    const SteerSlot tractor_steer{SteerSlot::kInput, 0}, trailer_steer{SteerSlot::kParameter, kHeldInput};
    return {constant_rate_body<kStates, kInputs, kParameters>(0, tractor_motion(frozen.tractor), tractor_steer,
                                                              trailer_steer),
            constant_rate_body<kStates, kInputs, kParameters>(3, trailer_motion(frozen.trailer), tractor_steer,
                                                              trailer_steer)};
  }

 private:
  VehicleGeometry geometry_{};
};

}  // namespace hitch::model
