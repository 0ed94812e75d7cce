#pragma once
// Explicit fourth-order Runge-Kutta over one shooting interval, with forward sensitivities:
// the exact derivative of the discrete map x+ = F(x, u, p) (not of the continuous flow), so a
// Gauss-Newton step sees the same function it linearizes. Generic over a model view with the
// interface of components/model/tractor_trailer_model.hpp; fixed-size, never allocates.
// u and p are constant over the interval: a view that offers freeze(u, p) (its input-only
// terms, trig calls mostly) has them evaluated once per interval instead of once per stage.
#include <Eigen/Core>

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

template <class Model>
class Rk4Integrator {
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
  Rk4Integrator(const Model& model, double interval_s, int substeps = 1) noexcept
      : model_(model), interval_s_(interval_s), substeps_(substeps < 1 ? 1 : substeps) {}

  const Model& model() const noexcept { return model_; }
  double interval_s() const noexcept { return interval_s_; }
  int substeps() const noexcept { return substeps_; }

  State step(const State& x, const Input& u, const Parameters& p) const noexcept {
    const double h = interval_s_ / substeps_;
    const FixedInputModel<Model> model(model_, u, p);
    State xs = x;
    for (int s = 0; s < substeps_; ++s) {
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
    const double h = interval_s_ / substeps_;
    x_next = x;
    a.setIdentity();
    b.setZero();
    if constexpr (kParameters) c.setZero();
    const FixedInputModel<Model> model(model_, u, p);
    Stage k1, k2, k3, k4;
    for (int s = 0; s < substeps_; ++s) {
      stage<kParameters>(model, x_next, nullptr, 0.0, k1);
      stage<kParameters>(model, x_next, &k1, 0.5 * h, k2);
      stage<kParameters>(model, x_next, &k2, 0.5 * h, k3);
      stage<kParameters>(model, x_next, &k3, h, k4);
      // Local sensitivities of this substep, then the chain rule across substeps.
      const StateJacobian a_step =
          StateJacobian::Identity() + (h / 6.0) * (k1.k_x + 2.0 * k2.k_x + 2.0 * k3.k_x + k4.k_x);
      const InputJacobian b_step = (h / 6.0) * (k1.k_u + 2.0 * k2.k_u + 2.0 * k3.k_u + k4.k_u);
      x_next += (h / 6.0) * (k1.k + 2.0 * k2.k + 2.0 * k3.k + k4.k);
      if (s == 0) {
        a = a_step;
        b = b_step;
      } else {
        b = (a_step.lazyProduct(b) + b_step).eval();
        a = a_step.lazyProduct(a).eval();
      }
      if constexpr (kParameters) {
        const ParameterJacobian c_step = (h / 6.0) * (k1.k_p + 2.0 * k2.k_p + 2.0 * k3.k_p + k4.k_p);
        c = (s == 0) ? c_step : (a_step.lazyProduct(c) + c_step).eval();
      }
    }
  }

  Model model_;
  double interval_s_;
  int substeps_;
};

}  // namespace hitch::ocp
