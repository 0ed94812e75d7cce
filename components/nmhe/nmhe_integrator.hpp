#pragma once
// The RK4 map of the estimator's model with its sensitivities, in closed form. Over one
// interval the slips, the steering angles, v and beta are constant, and in eq. (1) the yaw rates
// depend on nothing else, so both yaws are linear in time and every RK4 stage is known from the
// interval's start: the stage yaws are theta, theta + h/2 omega (stages 2 and 3) and
// theta + h omega. This is the same discrete map, and the same exact derivatives, as
// ocp::Rk4Integrator computes for any model by the chain rule through its four stages
// (NmheIntegratorTest compares them), at a fraction of the work: three sine-cosine pairs per
// body, and the sparse Jacobian written entry by entry instead of 9 x 9 products per stage.
//
// It is ocp::Rk4Integrator's specialization for NmheModel, so the OCP solver and the estimator
// use it wherever they integrate the estimator's model.
#include <Eigen/Core>

#include <cmath>

#include "components/model/subsystem_kinematics.hpp"
#include "components/nmhe/nmhe_model.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::nmhe {

class NmheIntegrator {
 public:
  static constexpr int NX = NmheModel::kStates;
  static constexpr int NU = NmheModel::kInputs;
  static constexpr int NP = NmheModel::kParameters;
  using State = NmheModel::State;
  using Input = NmheModel::Input;
  using Parameters = NmheModel::Parameters;
  using StateJacobian = NmheModel::StateJacobian;
  using InputJacobian = NmheModel::InputJacobian;
  using ParameterJacobian = NmheModel::ParameterJacobian;

  // interval_s is split into `substeps` equal RK4 steps (substeps >= 1 is the caller's duty).
  NmheIntegrator(const NmheModel& model, double interval_s, int substeps = 1) noexcept
      : model_(model), interval_s_(interval_s), substeps_(substeps < 1 ? 1 : substeps) {}

  const NmheModel& model() const noexcept { return model_; }
  double interval_s() const noexcept { return interval_s_; }
  int substeps() const noexcept { return substeps_; }

  State step(const State& x, const Input& u, const Parameters& p) const noexcept {
    const Rates r = rates(x, u, p);
    const double h = interval_s_ / substeps_;
    State xs = x;
    for (int s = 0; s < substeps_; ++s) {
      advance_body<kTractorX>(r.tractor, h, xs);
      advance_body<kTrailerX>(r.trailer, h, xs);
    }
    return xs;
  }

  // x_next = F(x, u, p), a = dF/dx, b = dF/du.
  void step_with_sensitivities(const State& x, const Input& u, const Parameters& p, State& x_next,
                               StateJacobian& a, InputJacobian& b) const noexcept {
    ParameterJacobian unused;
    integrate<false>(x, u, p, x_next, a, b, unused);
  }

  // Also c = dF/dp (v and beta; the node weights do not enter the flow).
  void step_with_sensitivities(const State& x, const Input& u, const Parameters& p, State& x_next,
                               StateJacobian& a, InputJacobian& b, ParameterJacobian& c) const noexcept {
    integrate<true>(x, u, p, x_next, a, b, c);
  }

 private:
  // What one body's motion over an interval depends on: its ground speed s = mu v, its yaw rate
  // omega, and their derivatives with respect to every constant of the interval.
  struct BodyRate {
    double speed = 0.0;
    double yaw_rate = 0.0;
    // d/d(logit mu, logit kappa, logit eta), d/d(delta_t, delta_i), d/d(v, beta)
    Eigen::Vector3d speed_slip = Eigen::Vector3d::Zero();
    Eigen::Vector3d rate_slip = Eigen::Vector3d::Zero();
    Eigen::Vector2d rate_input = Eigen::Vector2d::Zero();
    Eigen::Vector2d speed_parameter = Eigen::Vector2d::Zero();
    Eigen::Vector2d rate_parameter = Eigen::Vector2d::Zero();
  };
  struct Rates {
    BodyRate tractor;
    BodyRate trailer;
  };

  Rates rates(const State& x, const Input& u, const Parameters& p) const noexcept {
    const SlipMap& map = model_.slip_map();
    model::CommonParameters base_p;
    base_p << p(kNodeSpeed), p(kNodeHitchAngle), map.slip(x(kLongitudinalSlip)), map.slip(x(kTractorSideSlip)),
        map.slip(x(kTrailerSideSlip));
    const Eigen::Vector3d dslip(map.derivative(x(kLongitudinalSlip)), map.derivative(x(kTractorSideSlip)),
                                map.derivative(x(kTrailerSideSlip)));
    const model::TractorTerms t = model::tractor_terms(model_.geometry(), u(0), base_p);
    const model::TrailerTerms i = model::trailer_terms(model_.geometry(), u(0), u(1), base_p);
    Rates r;
    BodyRate& a = r.tractor;
    a.speed = t.speed;
    a.yaw_rate = t.speed * t.steer_rate;
    a.speed_slip << t.v * dslip(0), 0.0, 0.0;
    a.rate_slip << t.v * t.steer_rate * dslip(0), t.speed * t.d_steer_rate * t.steer_rad * dslip(1), 0.0;
    a.rate_input << t.speed * t.d_steer_rate * t.kappa, 0.0;
    a.speed_parameter << t.mu, 0.0;
    a.rate_parameter << t.mu * t.steer_rate, 0.0;
    BodyRate& b = r.trailer;
    const double rate_per_g = i.speed * i.inv_length;
    b.speed = i.speed;
    b.yaw_rate = rate_per_g * i.g;
    b.speed_slip << i.v * dslip(0), 0.0, 0.0;
    b.rate_slip << i.v * i.inv_length * i.g * dslip(0), rate_per_g * i.dg_dsteer * i.tractor_steer_rad * dslip(1),
        rate_per_g * i.dg_djoint * i.trailer_steer_rad * dslip(2);
    b.rate_input << rate_per_g * i.dg_dsteer * i.kappa, rate_per_g * i.dg_djoint * i.eta;
    b.speed_parameter << i.mu, 0.0;
    b.rate_parameter << i.mu * i.inv_length * i.g, rate_per_g * i.dg_djoint;
    return r;
  }

  // The RK4 stage sums of one body over a step h from yaw `yaw`: sum_cos = cos k1 + 2 cos k2 +
  // 2 cos k3 + cos k4 (k2 and k3 at the same yaw), likewise sum_sin, and their derivatives with
  // respect to the yaw rate.
  struct StageSums {
    double sum_cos, sum_sin, dcos_drate, dsin_drate;
  };
  static StageSums stage_sums(double yaw, double yaw_rate, double h) noexcept {
    const double mid = yaw + 0.5 * h * yaw_rate;
    const double end = yaw + h * yaw_rate;
    const double c1 = std::cos(yaw), s1 = std::sin(yaw);
    const double c2 = std::cos(mid), s2 = std::sin(mid);
    const double c4 = std::cos(end), s4 = std::sin(end);
    return {c1 + 4.0 * c2 + c4, s1 + 4.0 * s2 + s4, -h * (2.0 * s2 + s4), h * (2.0 * c2 + c4)};
  }

  template <int kFirst>
  static void advance_body(const BodyRate& r, double h, State& x) noexcept {
    const StageSums sums = stage_sums(x(kFirst + 2), r.yaw_rate, h);
    x(kFirst) += (h / 6.0) * r.speed * sums.sum_cos;
    x(kFirst + 1) += (h / 6.0) * r.speed * sums.sum_sin;
    x(kFirst + 2) += h * r.yaw_rate;
  }

  // One step's map and its Jacobian rows for one body (rows kFirst..kFirst+2).
  template <int kFirst, bool kParameters>
  static void body_step(const BodyRate& r, double h, State& x, StateJacobian& a, InputJacobian& b,
                        ParameterJacobian& c) noexcept {
    const StageSums sums = stage_sums(x(kFirst + 2), r.yaw_rate, h);
    const double w = h / 6.0;
    x(kFirst) += w * r.speed * sums.sum_cos;
    x(kFirst + 1) += w * r.speed * sums.sum_sin;
    x(kFirst + 2) += h * r.yaw_rate;
    const int yaw = kFirst + 2;
    a(kFirst, yaw) = -w * r.speed * sums.sum_sin;
    a(kFirst + 1, yaw) = w * r.speed * sums.sum_cos;
    // d/dq of (w s sum_cos, w s sum_sin, h omega) for every constant q of the interval.
    auto rows = [&](double ds, double drate, double& dx, double& dy, double& dyaw) {
      dx = w * (ds * sums.sum_cos + r.speed * sums.dcos_drate * drate);
      dy = w * (ds * sums.sum_sin + r.speed * sums.dsin_drate * drate);
      dyaw = h * drate;
    };
    for (int j = 0; j < 3; ++j) {
      rows(r.speed_slip(j), r.rate_slip(j), a(kFirst, kLongitudinalSlip + j), a(kFirst + 1, kLongitudinalSlip + j),
           a(yaw, kLongitudinalSlip + j));
    }
    for (int j = 0; j < NU; ++j) rows(0.0, r.rate_input(j), b(kFirst, j), b(kFirst + 1, j), b(yaw, j));
    if constexpr (kParameters) {
      for (int j = 0; j < 2; ++j) {
        rows(r.speed_parameter(j), r.rate_parameter(j), c(kFirst, j), c(kFirst + 1, j), c(yaw, j));
      }
    }
  }

  template <bool kParameters>
  void integrate(const State& x, const Input& u, const Parameters& p, State& x_next, StateJacobian& a,
                 InputJacobian& b, ParameterJacobian& c) const noexcept {
    const Rates r = rates(x, u, p);
    const double h = interval_s_ / substeps_;
    x_next = x;
    a.setIdentity();
    b.setZero();
    if constexpr (kParameters) c.setZero();
    body_step<kTractorX, kParameters>(r.tractor, h, x_next, a, b, c);
    body_step<kTrailerX, kParameters>(r.trailer, h, x_next, a, b, c);
    // Further substeps: the same rates (constant over the interval), chained.
    for (int s = 1; s < substeps_; ++s) {
      StateJacobian a_step = StateJacobian::Identity();
      InputJacobian b_step = InputJacobian::Zero();
      ParameterJacobian c_step = ParameterJacobian::Zero();
      body_step<kTractorX, kParameters>(r.tractor, h, x_next, a_step, b_step, c_step);
      body_step<kTrailerX, kParameters>(r.trailer, h, x_next, a_step, b_step, c_step);
      b = (a_step.lazyProduct(b) + b_step).eval();
      if constexpr (kParameters) c = (a_step.lazyProduct(c) + c_step).eval();
      a = a_step.lazyProduct(a).eval();
    }
  }

  NmheModel model_;
  double interval_s_;
  int substeps_;
};

}  // namespace hitch::nmhe

namespace hitch::ocp {

template <>
class Rk4Integrator<nmhe::NmheModel> : public nmhe::NmheIntegrator {
 public:
  using nmhe::NmheIntegrator::NmheIntegrator;
};

}  // namespace hitch::ocp
