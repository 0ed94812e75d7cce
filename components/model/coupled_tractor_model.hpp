#pragma once
// The cooperative tractor's model view with the drawbar's reaction on the tractor
// (components/model/sdd.md, "Coupled tractor model"). Same states, input and parameters as
// TractorInputModel plus two parameters: x = (x_t, y_t, theta, x_i, y_i, psi), u = delta_t,
// p = (v, beta, mu, kappa, eta, delta_i held from the trailer's shared plan, F_0, F_a). The trailer
// half is paper eq. (1); the tractor half adds the change of what the trailer does to it through
// the drawbar:
//
//   F_d = -m_c mu v psi'_kin - R sin(psi - theta)            lateral drawbar force on the tractor at
//                                                           RJ1, to its left [N]
//   dF = F_d + F_a - F_0                                     its change from the force now, F_0
//   theta' = mu v (tan(kappa delta_t) / L_t - k_yaw dF)      the change's moment about the rear axle
//                                                           turns the tractor against its tyres
//   (x_t', y_t') += mu v k_slip dF (-sin theta, cos theta)   and its rear axle slips sideways
//
// Only the change: the estimator's tractor side slip kappa is fitted to the tractor's measured
// response, which already holds the push of now; predicting the whole force on top of it counts
// that part twice (docs/results.md). F_0 (baseline_drawbar_n) is the force with the measured
// tractor steering, the trailer's plan for now and the measured hitch angle; with F_0 = 0 the
// model predicts the whole force.
//
// Quasi-static linear tyres: with the front force F_f = F_d c / L_t (moment about the rear axle)
// and the rear force F_r = -F_d (1 + c / L_t) (lateral balance), each axle's slip angle is
// -F / C_alpha, so k_slip = (1 + c / L_t) / C_r and k_yaw = (c / (L_t C_f) + k_slip) / L_t, with c
// RJ1's distance behind the rear axle. The trailer (and drawbar) is pinned at RJ1: its centripetal
// force m_i mu v psi' is shared between its axle and the pin by the moment about the pin, the
// pin's part m_c = m_i a_i / (RJ1 to the trailer axle), a_i its centre of gravity ahead of the
// axle; its rolling resistance R pulls back along its heading. psi'_kin is the trailer's yaw rate
// of eq. (1) with the held delta_i, so the trailer's plan reaches the tractor's prediction.
//
// F_a: what eq. (1)'s held hitch angle leaves out, the trailer's yaw dynamics along the horizon,
// computed over the whole horizon from both plans (components/nmpc/coupled_tractor_problem.hpp,
// node_forces) and held per node: the pin's share of the trailer's yaw acceleration,
// J_c psi'' with J_c = (I_i + m_i a_i^2) / (RJ1 to the trailer axle) (moments about the trailer
// axle), and of the centripetal force at the trailer's lagged yaw rate instead of eq. (1)'s.
#include <Eigen/Core>

#include <cmath>

#include "components/model/drawbar_coupling.hpp"
#include "components/model/subsystem_models.hpp"

namespace hitch::model {

// The gains of the header comment, from the coupling and the tractor's wheelbase.
struct DrawbarGains {
  double pin_mass_kg = 0.0;        // m_c
  double rolling_resistance_n = 0.0;
  double yaw_per_n = 0.0;          // k_yaw [1/(m N)]
  double slip_per_n = 0.0;         // k_slip [1/N]
  double yaw_acceleration_kg_m = 0.0;  // J_c: the pin's force per trailer yaw acceleration [N s^2]
};

inline DrawbarGains drawbar_gains(const DrawbarCoupling& c, double tractor_wheelbase_m) noexcept {
  DrawbarGains g;
  g.pin_mass_kg = c.trailer_mass_kg * c.trailer_cg_ahead_of_axle_m / c.rj1_to_trailer_axle_m;
  g.rolling_resistance_n = c.trailer_rolling_resistance_n;
  g.yaw_acceleration_kg_m =
      (c.trailer_yaw_inertia_kg_m2 + c.trailer_mass_kg * c.trailer_cg_ahead_of_axle_m * c.trailer_cg_ahead_of_axle_m) /
      c.rj1_to_trailer_axle_m;
  const double lever = c.rj1_behind_rear_axle_m / tractor_wheelbase_m;
  g.slip_per_n = (1.0 + lever) / c.rear_cornering_stiffness_n_per_rad;
  g.yaw_per_n = (lever / c.front_cornering_stiffness_n_per_rad + g.slip_per_n) / tractor_wheelbase_m;
  return g;
}

// The index of F_0 in the coupled model's parameters.
inline constexpr int kBaselineDrawbarForce = kHeldInput + 1;
// The index of the node's yaw-acceleration force F_a (header comment).
inline constexpr int kYawAccelerationForce = kHeldInput + 2;

class CoupledTractorModel : public ModelTypes<6, 1, kCommonParameters + 3> {
 public:
  CoupledTractorModel() = default;
  CoupledTractorModel(const VehicleGeometry& geometry, const DrawbarCoupling& coupling)
      : geometry_(geometry), gains_(drawbar_gains(coupling, geometry.tractor_wheelbase_m)) {}
  const VehicleGeometry& geometry() const noexcept { return geometry_; }
  const DrawbarGains& gains() const noexcept { return gains_; }

  struct Frozen {
    TractorTerms tractor;
    TrailerTerms trailer;
    double baseline_n = 0.0;  // F_0
    double yaw_acceleration_n = 0.0;  // F_a
  };
  Frozen freeze(const Input& u, const Parameters& p) const noexcept {
    const CommonParameters common = p.head<kCommonParameters>();
    return {tractor_terms(geometry_, u(0), common), trailer_terms(geometry_, u(0), p(kHeldInput), common),
            p(kBaselineDrawbarForce), p(kYawAccelerationForce)};
  }

  // The lateral drawbar force on the tractor [N] (header comment), whole.
  double drawbar_lateral_n(const State& x, const Frozen& z) const noexcept {
    const double trailer_yaw_rate = z.trailer.speed * z.trailer.inv_length * z.trailer.g;
    return -gains_.pin_mass_kg * z.trailer.speed * trailer_yaw_rate -
           gains_.rolling_resistance_n * std::sin(x(5) - x(2));
  }
  // Its change from F_0, which the tractor's prediction adds.
  double drawbar_change_n(const State& x, const Frozen& z) const noexcept {
    return drawbar_lateral_n(x, z) + z.yaw_acceleration_n - z.baseline_n;
  }

  // F_0: the force with the tractor's steering and the trailer's held steering of now, at the
  // hitch angle beta = theta - psi of the common parameters.
  double baseline_drawbar_n(double tractor_steer_rad, double trailer_steer_rad, const CommonParameters& common) const noexcept {
    const TrailerTerms t = trailer_terms(geometry_, tractor_steer_rad, trailer_steer_rad, common);
    const double trailer_yaw_rate = t.speed * t.inv_length * t.g;
    return -gains_.pin_mass_kg * t.speed * trailer_yaw_rate + gains_.rolling_resistance_n * std::sin(common(kHitchAngle));
  }

  // The trailer's yaw rate of eq. (1) and the tractor's kinematic yaw rate [rad/s] at the hitch
  // angle of common, with the two steering angles given: what the yaw-acceleration force's
  // articulation prediction integrates (components/nmpc/coupled_tractor_problem.hpp).
  struct YawRates {
    double tractor_rad_per_s = 0.0;
    double trailer_rad_per_s = 0.0;
  };
  YawRates yaw_rates(double tractor_steer_rad, double trailer_steer_rad, const CommonParameters& common) const noexcept {
    const TractorTerms a = tractor_terms(geometry_, tractor_steer_rad, common);
    const TrailerTerms t = trailer_terms(geometry_, tractor_steer_rad, trailer_steer_rad, common);
    return {a.speed * a.steer_rate, t.speed * t.inv_length * t.g};
  }

  State flow(const State& x, const Frozen& z) const noexcept {
    const double force = drawbar_change_n(x, z);
    const double sideways = z.tractor.speed * gains_.slip_per_n * force;
    const double cos_yaw = std::cos(x(2));
    const double sin_yaw = std::sin(x(2));
    State f;
    f << z.tractor.speed * cos_yaw - sideways * sin_yaw, z.tractor.speed * sin_yaw + sideways * cos_yaw,
        z.tractor.speed * (z.tractor.steer_rate - gains_.yaw_per_n * force), trailer_flow(z.trailer, x.tail<3>());
    return f;
  }
  State flow(const State& x, const Input& u, const Parameters& p) const noexcept { return flow(x, freeze(u, p)); }

  void linearize(const State& x, const Frozen& z, State& f, StateJacobian& f_x, InputJacobian& f_u,
                 ParameterJacobian& f_p) const noexcept {
    BodyRates tractor;
    BodyRates trailer;
    tractor_rates(z.tractor, x.head<3>(), tractor);
    trailer_rates(z.trailer, x.tail<3>(), trailer);
    f_x.setZero();
    f_x.topLeftCorner<3, 3>() = tractor.f_x;
    f_x.bottomRightCorner<3, 3>() = trailer.f_x;
    f_u << tractor.f_tractor_steer, trailer.f_tractor_steer;
    f_p.setZero();
    f_p.topLeftCorner<3, kCommonParameters>() = tractor.f_p;
    f_p.bottomLeftCorner<3, kCommonParameters>() = trailer.f_p;
    f_p.col(kHeldInput) << tractor.f_trailer_steer, trailer.f_trailer_steer;

    // The drawbar terms: F_d depends on theta and psi (the drag's direction) and, through the
    // trailer's kinematic yaw rate f_trailer(2), on delta_t, delta_i and the parameters.
    const double force = drawbar_change_n(x, z);
    const double drag_cos = gains_.rolling_resistance_n * std::cos(x(5) - x(2));
    const double speed = z.tractor.speed;
    const double pin = gains_.pin_mass_kg * speed;  // F_d = -pin psi'_kin - R sin(psi - theta)
    // dF/dx (only theta and psi), dF/du, dF/dp (dF/dF_0 = -1).
    Eigen::Matrix<double, 1, 6> force_x = Eigen::Matrix<double, 1, 6>::Zero();
    force_x(2) = drag_cos;
    force_x(5) = -drag_cos;
    const double force_u = -pin * trailer.f_tractor_steer(2);
    Eigen::Matrix<double, 1, kCommonParameters + 3> force_p;
    force_p.head<kCommonParameters>() = -pin * trailer.f_p.row(2);
    force_p(kHeldInput) = -pin * trailer.f_trailer_steer(2);
    force_p(kBaselineDrawbarForce) = -1.0;
    force_p(kYawAccelerationForce) = 1.0;
    // The pin's term is -m_c (mu v) psi'_kin: its own factor mu v moves with v and mu too.
    const double trailer_yaw_rate = trailer.f(2);
    force_p(kSpeed) += -gains_.pin_mass_kg * z.tractor.mu * trailer_yaw_rate;
    force_p(kLongitudinalSlip) += -gains_.pin_mass_kg * z.tractor.v * trailer_yaw_rate;

    const double cos_yaw = std::cos(x(2));
    const double sin_yaw = std::sin(x(2));
    const double sideways = speed * gains_.slip_per_n * force;
    f << tractor.f(0) - sideways * sin_yaw, tractor.f(1) + sideways * cos_yaw,
        tractor.f(2) - speed * gains_.yaw_per_n * force, trailer.f;

    // Rows 0..2 of the tractor: d/d(force) and the explicit dependences.
    const Eigen::Vector3d per_force(-speed * gains_.slip_per_n * sin_yaw, speed * gains_.slip_per_n * cos_yaw,
                                    -speed * gains_.yaw_per_n);
    f_x.topRows<3>() += per_force * force_x;
    f_x(0, 2) += -sideways * cos_yaw;
    f_x(1, 2) += -sideways * sin_yaw;
    f_u.topRows<3>() += per_force * force_u;
    f_p.topRows<3>() += per_force * force_p;
    // The factor mu v in front of the drawbar terms.
    const Eigen::Vector3d per_speed(-gains_.slip_per_n * force * sin_yaw, gains_.slip_per_n * force * cos_yaw,
                                    -gains_.yaw_per_n * force);
    f_p.col(kSpeed).head<3>() += z.tractor.mu * per_speed;
    f_p.col(kLongitudinalSlip).head<3>() += z.tractor.v * per_speed;
  }
  void linearize(const State& x, const Input& u, const Parameters& p, State& f, StateJacobian& f_x,
                 InputJacobian& f_u, ParameterJacobian& f_p) const noexcept {
    linearize(x, freeze(u, p), f, f_x, f_u, f_p);
  }

 private:
  VehicleGeometry geometry_{};
  DrawbarGains gains_ = drawbar_gains(DrawbarCoupling{}, VehicleGeometry{}.tractor_wheelbase_m);
};

}  // namespace hitch::model
