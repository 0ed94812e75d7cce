#pragma once
// Explicit fourth-order Runge-Kutta over one shooting interval, with forward sensitivities:
// the exact derivative of the discrete map x+ = F(x, u, p) (not of the continuous flow), so a
// Gauss-Newton step sees the same function it linearizes. Generic over a model view with the
// interface of components/model/tractor_trailer_model.hpp; fixed-size, never allocates.
// u and p are constant over the interval: a view that offers freeze(u, p) (its input-only
// terms, trig calls mostly) has them evaluated once per interval instead of once per stage.
//
// Two forms of the same map:
//   stages       k1..k4 and the chain rule through them (any model);
//   closed form  for a model made of rigid bodies that move at a ground speed and a yaw rate
//                constant over the interval (ConstantRateBodies: every view of paper eq. (1)).
//                Each body's yaw is then linear in time and every stage is known from the
//                interval's start (stage yaws theta, theta + h/2 omega twice, theta + h omega):
//                three sine-cosine pairs per body and the Jacobian written row by row instead
//                of four stages of NX x NX products. Rk4Integrator picks it when the model
//                offers it; Rk4Integrator<Model, false> is the stage form on any model (the
//                tests compare the two).
#include <Eigen/Core>

#include <array>
#include <cmath>

namespace hitch::ocp {

template <class Model>
concept FreezesInputs = requires(const Model& m, const typename Model::State& x, const typename Model::Input& u,
                                 const typename Model::Parameters& p) {
  m.flow(x, m.freeze(u, p));
};

// A model view at fixed (u, p), as the RK4 stages of one interval see it.
template <class Model>
class FixedInputModel {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Parameters = typename Model::Parameters;

  FixedInputModel(const Model& model, const Input& u, const Parameters& p) noexcept
      : model_(model), u_(u), p_(p) {
    if constexpr (FreezesInputs<Model>) frozen_ = model.freeze(u, p);
  }

  State flow(const State& x) const noexcept {
    if constexpr (FreezesInputs<Model>) {
      return model_.flow(x, frozen_);
    } else {
      return model_.flow(x, u_, p_);
    }
  }

  void linearize(const State& x, State& f, typename Model::StateJacobian& f_x, typename Model::InputJacobian& f_u,
                 typename Model::ParameterJacobian& f_p) const noexcept {
    if constexpr (FreezesInputs<Model>) {
      model_.linearize(x, frozen_, f, f_x, f_u, f_p);
    } else {
      model_.linearize(x, u_, p_, f, f_x, f_u, f_p);
    }
  }

 private:
  template <class M>
  struct FrozenOf {
    struct type {};
  };
  template <FreezesInputs M>
  struct FrozenOf<M> {
    using type = typename M::Frozen;
  };
  using Frozen = typename FrozenOf<Model>::type;

  const Model& model_;
  const Input& u_;
  const Parameters& p_;
  Frozen frozen_{};
};

// A model view whose bodies move at constant speed and yaw rate over an interval:
// body_rates(x, u, p) returns one model::ConstantRateBody per body (subsystem_kinematics.hpp).
template <class Model>
concept ConstantRateBodies = requires(const Model& m, const typename Model::State& x, const typename Model::Input& u,
                                      const typename Model::Parameters& p) {
  { m.body_rates(x, u, p) };
};

// What both forms share: the types, the interval and the chain rule across substeps.
template <class Model>
class Rk4Base {
 public:
  static constexpr int NX = Model::kStates;
  static constexpr int NU = Model::kInputs;
  static constexpr int NP = Model::kParameters;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Parameters = typename Model::Parameters;
  using StateJacobian = Eigen::Matrix<double, NX, NX>;
  using InputJacobian = Eigen::Matrix<double, NX, NU>;
  using ParameterJacobian = Eigen::Matrix<double, NX, NP>;

  // interval_s is split into `substeps` equal RK4 steps (substeps >= 1 is the caller's duty).
  Rk4Base(const Model& model, double interval_s, int substeps) noexcept
      : model_(model), interval_s_(interval_s), substeps_(substeps < 1 ? 1 : substeps) {}

  const Model& model() const noexcept { return model_; }
  double interval_s() const noexcept { return interval_s_; }
  int substeps() const noexcept { return substeps_; }

 protected:
  double substep_s() const noexcept { return interval_s_ / substeps_; }

  // The sensitivities of substeps 0..s-1 (a, b, c) followed by substep s's own.
  template <bool kParameters>
  static void chain(int s, const StateJacobian& a_step, const InputJacobian& b_step, const ParameterJacobian& c_step,
                    StateJacobian& a, InputJacobian& b, ParameterJacobian& c) noexcept {
    if (s == 0) {
      a = a_step;
      b = b_step;
      if constexpr (kParameters) c = c_step;
      return;
    }
    b = (a_step.lazyProduct(b) + b_step).eval();
    if constexpr (kParameters) c = (a_step.lazyProduct(c) + c_step).eval();
    a = a_step.lazyProduct(a).eval();
  }

  Model model_;
  double interval_s_;
  int substeps_;
};

template <class Model, bool kClosedForm = ConstantRateBodies<Model>>
class Rk4Integrator;

// The stage form.
template <class Model>
class Rk4Integrator<Model, false> : public Rk4Base<Model> {
  using Base = Rk4Base<Model>;

 public:
  using typename Base::Input;
  using typename Base::InputJacobian;
  using typename Base::ParameterJacobian;
  using typename Base::Parameters;
  using typename Base::State;
  using typename Base::StateJacobian;

  Rk4Integrator(const Model& model, double interval_s, int substeps = 1) noexcept
      : Base(model, interval_s, substeps) {}

  State step(const State& x, const Input& u, const Parameters& p) const noexcept {
    const double h = this->substep_s();
    const FixedInputModel<Model> model(this->model_, u, p);
    State xs = x;
    for (int s = 0; s < this->substeps_; ++s) {
      const State k1 = model.flow(xs);
      const State k2 = model.flow(xs + 0.5 * h * k1);
      const State k3 = model.flow(xs + 0.5 * h * k2);
      const State k4 = model.flow(xs + h * k3);
      xs += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return xs;
  }

  // x_next = F(x, u, p), a = dF/dx, b = dF/du.
  void step_with_sensitivities(const State& x, const Input& u, const Parameters& p, State& x_next,
                               StateJacobian& a, InputJacobian& b) const noexcept {
    ParameterJacobian unused;
    integrate<false>(x, u, p, x_next, a, b, unused);
  }

  // Also c = dF/dp (the estimator treats slip parameters as states).
  void step_with_sensitivities(const State& x, const Input& u, const Parameters& p, State& x_next,
                               StateJacobian& a, InputJacobian& b, ParameterJacobian& c) const noexcept {
    integrate<true>(x, u, p, x_next, a, b, c);
  }

 private:
  // One RK4 stage: k = f(x_stage), with x_stage = x + weight * k_prev, and the chain rule
  // through x_stage (dk/dz = f_x dx_stage/dz + f_z).
  struct Stage {
    State k;
    StateJacobian k_x;
    InputJacobian k_u;
    ParameterJacobian k_p;
  };

  template <bool kParameters>
  static void stage(const FixedInputModel<Model>& model, const State& x, const Stage* previous, double weight,
                    Stage& out) noexcept {
    State x_stage = x;
    if (previous != nullptr) x_stage += weight * previous->k;
    typename Model::State f;
    typename Model::StateJacobian f_x;
    typename Model::InputJacobian f_u;
    typename Model::ParameterJacobian f_p;
    model.linearize(x_stage, f, f_x, f_u, f_p);
    out.k = f;
    if (previous == nullptr) {
      out.k_x = f_x;
      out.k_u = f_u;
      if constexpr (kParameters) out.k_p = f_p;
    } else {
      out.k_x = f_x;
      out.k_x.noalias() += (weight * f_x).lazyProduct(previous->k_x);
      out.k_u = f_u;
      out.k_u.noalias() += (weight * f_x).lazyProduct(previous->k_u);
      if constexpr (kParameters) {
        out.k_p = f_p;
        out.k_p.noalias() += (weight * f_x).lazyProduct(previous->k_p);
      }
    }
  }

  template <bool kParameters>
  void integrate(const State& x, const Input& u, const Parameters& p, State& x_next, StateJacobian& a,
                 InputJacobian& b, ParameterJacobian& c) const noexcept {
    const double h = this->substep_s();
    x_next = x;
    const FixedInputModel<Model> model(this->model_, u, p);
    Stage k1, k2, k3, k4;
    ParameterJacobian c_step;
    for (int s = 0; s < this->substeps_; ++s) {
      stage<kParameters>(model, x_next, nullptr, 0.0, k1);
      stage<kParameters>(model, x_next, &k1, 0.5 * h, k2);
      stage<kParameters>(model, x_next, &k2, 0.5 * h, k3);
      stage<kParameters>(model, x_next, &k3, h, k4);
      const StateJacobian a_step =
          StateJacobian::Identity() + (h / 6.0) * (k1.k_x + 2.0 * k2.k_x + 2.0 * k3.k_x + k4.k_x);
      const InputJacobian b_step = (h / 6.0) * (k1.k_u + 2.0 * k2.k_u + 2.0 * k3.k_u + k4.k_u);
      if constexpr (kParameters) c_step = (h / 6.0) * (k1.k_p + 2.0 * k2.k_p + 2.0 * k3.k_p + k4.k_p);
      x_next += (h / 6.0) * (k1.k + 2.0 * k2.k + 2.0 * k3.k + k4.k);
      Base::template chain<kParameters>(s, a_step, b_step, c_step, a, b, c);
    }
  }
};

// The closed form. A body's pose (x, y, yaw) at rows f..f+2 advances over a step h as
//   x += h/6 s (cos y1 + 4 cos y2 + cos y4),  y += h/6 s (sin y1 + 4 sin y2 + sin y4),
//   yaw += h omega,  with y1 = yaw, y2 = yaw + h/2 omega, y4 = yaw + h omega,
// and s, omega functions of the interval's constants only (inputs, parameters, states that no
// body moves), so the substeps of an interval share them.
template <class Model>
class Rk4Integrator<Model, true> : public Rk4Base<Model> {
  using Base = Rk4Base<Model>;

 public:
  using typename Base::Input;
  using typename Base::InputJacobian;
  using typename Base::ParameterJacobian;
  using typename Base::Parameters;
  using typename Base::State;
  using typename Base::StateJacobian;

  Rk4Integrator(const Model& model, double interval_s, int substeps = 1) noexcept
      : Base(model, interval_s, substeps) {}

  State step(const State& x, const Input& u, const Parameters& p) const noexcept {
    const auto bodies = this->model_.body_rates(x, u, p);
    const double h = this->substep_s();
    State xs = x;
    for (int s = 0; s < this->substeps_; ++s) {
      for (const auto& body : bodies) {
        const StageSums sums = stage_sums(xs(body.first_state + 2), body.yaw_rate, h);
        advance(body, sums, h, xs);
      }
    }
    return xs;
  }

  // x_next = F(x, u, p), a = dF/dx, b = dF/du.
  void step_with_sensitivities(const State& x, const Input& u, const Parameters& p, State& x_next,
                               StateJacobian& a, InputJacobian& b) const noexcept {
    ParameterJacobian unused;
    integrate<false>(x, u, p, x_next, a, b, unused);
  }

  // Also c = dF/dp.
  void step_with_sensitivities(const State& x, const Input& u, const Parameters& p, State& x_next,
                               StateJacobian& a, InputJacobian& b, ParameterJacobian& c) const noexcept {
    integrate<true>(x, u, p, x_next, a, b, c);
  }

 private:
  // The stage sums of one body over a step h from `yaw`: sum_cos = cos y1 + 4 cos y2 + cos y4,
  // likewise sum_sin, and their derivatives with respect to the yaw rate.
  struct StageSums {
    double sum_cos, sum_sin, dcos_drate, dsin_drate;
  };
  // The mid and end yaws by the angle sum from (yaw, half the step's turn): two sine-cosine
  // pairs instead of three.
  static StageSums stage_sums(double yaw, double yaw_rate, double h) noexcept {
    const double half_turn = 0.5 * h * yaw_rate;
    const double c1 = std::cos(yaw), s1 = std::sin(yaw);
    const double ch = std::cos(half_turn), sh = std::sin(half_turn);
    const double c2 = c1 * ch - s1 * sh, s2 = s1 * ch + c1 * sh;
    const double c4 = c2 * ch - s2 * sh, s4 = s2 * ch + c2 * sh;
    return {c1 + 4.0 * c2 + c4, s1 + 4.0 * s2 + s4, -h * (2.0 * s2 + s4), h * (2.0 * c2 + c4)};
  }

  template <class Body>
  static void advance(const Body& body, const StageSums& sums, double h, State& x) noexcept {
    const int f = body.first_state;
    x(f) += (h / 6.0) * body.speed * sums.sum_cos;
    x(f + 1) += (h / 6.0) * body.speed * sums.sum_sin;
    x(f + 2) += h * body.yaw_rate;
  }

  // The rows f..f+2 of one step's Jacobians: d/dq (w s sum_cos, w s sum_sin, h omega) for every
  // constant q, from (ds/dq, domega/dq), and the pose's own yaw column.
  template <bool kParameters, class Body>
  static void body_rows(const Body& body, const StageSums& sums, double h, StateJacobian& a, InputJacobian& b,
                        ParameterJacobian& c) noexcept {
    const int f = body.first_state;
    const double w = h / 6.0;
    const double x_per_speed = w * sums.sum_cos, x_per_rate = w * body.speed * sums.dcos_drate;
    const double y_per_speed = w * sums.sum_sin, y_per_rate = w * body.speed * sums.dsin_drate;
    a.row(f).noalias() += x_per_speed * body.d_x.row(0) + x_per_rate * body.d_x.row(1);
    a.row(f + 1).noalias() += y_per_speed * body.d_x.row(0) + y_per_rate * body.d_x.row(1);
    a.row(f + 2).noalias() += h * body.d_x.row(1);
    a(f, f + 2) -= w * body.speed * sums.sum_sin;
    a(f + 1, f + 2) += w * body.speed * sums.sum_cos;
    b.row(f).noalias() += x_per_speed * body.d_u.row(0) + x_per_rate * body.d_u.row(1);
    b.row(f + 1).noalias() += y_per_speed * body.d_u.row(0) + y_per_rate * body.d_u.row(1);
    b.row(f + 2).noalias() += h * body.d_u.row(1);
    if constexpr (kParameters) {
      c.row(f).noalias() += x_per_speed * body.d_p.row(0) + x_per_rate * body.d_p.row(1);
      c.row(f + 1).noalias() += y_per_speed * body.d_p.row(0) + y_per_rate * body.d_p.row(1);
      c.row(f + 2).noalias() += h * body.d_p.row(1);
    }
  }

  template <bool kParameters>
  void integrate(const State& x, const Input& u, const Parameters& p, State& x_next, StateJacobian& a,
                 InputJacobian& b, ParameterJacobian& c) const noexcept {
    const auto bodies = this->model_.body_rates(x, u, p);
    const double h = this->substep_s();
    x_next = x;
    if (this->substeps_ == 1) {
      a.setIdentity();
      b.setZero();
      if constexpr (kParameters) c.setZero();
      for (const auto& body : bodies) {
        const StageSums sums = stage_sums(x_next(body.first_state + 2), body.yaw_rate, h);
        body_rows<kParameters>(body, sums, h, a, b, c);
        advance(body, sums, h, x_next);
      }
      return;
    }
    StateJacobian a_step;
    InputJacobian b_step;
    ParameterJacobian c_step;
    for (int s = 0; s < this->substeps_; ++s) {
      a_step.setIdentity();
      b_step.setZero();
      if constexpr (kParameters) c_step.setZero();
      for (const auto& body : bodies) {
        const StageSums sums = stage_sums(x_next(body.first_state + 2), body.yaw_rate, h);
        body_rows<kParameters>(body, sums, h, a_step, b_step, c_step);
        advance(body, sums, h, x_next);
      }
      Base::template chain<kParameters>(s, a_step, b_step, c_step, a, b, c);
    }
  }
};

}  // namespace hitch::ocp
