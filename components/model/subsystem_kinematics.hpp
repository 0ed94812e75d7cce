#pragma once
// The two halves of paper eq. (1) and their analytic derivatives. The model is decoupled: the
// tractor's rates depend on (x1, delta_t), the trailer's on (x2, delta_t, delta_i); every model
// view (tractor_trailer_model.hpp, subsystem_models.hpp) is assembled from these two.
//
// Each half is split in two: the terms that depend only on the inputs and parameters
// (tan(kappa delta_t), the hitch joint's sin and cos), which are constant over an RK4
// interval, and the yaw-dependent rest. An integrator freezes the first part once per
// interval; the one-shot functions tractor_rates() and trailer_rates() do both.
#include <Eigen/Core>

#include <array>
#include <cmath>

#include "components/model/vehicle_parameters.hpp"

namespace hitch::model {

using BodyState = Eigen::Matrix<double, 3, 1>;  // (x, y, yaw) of one body
using CommonParameters = Eigen::Matrix<double, kCommonParameters, 1>;

// Rates of one body and their derivatives w.r.t. its state, both steering angles and the
// common parameters.
struct BodyRates {
  BodyState f;
  Eigen::Matrix<double, 3, 3> f_x;
  BodyState f_tractor_steer;
  BodyState f_trailer_steer;
  Eigen::Matrix<double, 3, kCommonParameters> f_p;
};

// The input- and parameter-only terms of the tractor's rates.
struct TractorTerms {
  double v = 0.0;
  double mu = 0.0;
  double speed = 0.0;          // mu v
  double steer_rad = 0.0;      // delta_t
  double steer_rate = 0.0;     // tan(kappa delta_t) / L_t: yaw rate per unit speed
  double d_steer_rate = 0.0;   // d(steer_rate) / d(kappa delta_t) = sec^2(kappa delta_t) / L_t
  double kappa = 0.0;
};

// The input- and parameter-only terms of the trailer's rates (delta_t enters through the
// tractor's curvature l / L_t tan(kappa delta_t)).
struct TrailerTerms {
  double v = 0.0;
  double mu = 0.0;
  double speed = 0.0;
  double tractor_steer_rad = 0.0;
  double trailer_steer_rad = 0.0;
  double kappa = 0.0;
  double eta = 0.0;
  double inv_length = 0.0;     // 1 / L_i
  double g = 0.0;              // sin(joint) - l / L_t tan(kappa delta_t) cos(joint)
  double dg_djoint = 0.0;
  double dg_dsteer = 0.0;      // dg / d(kappa delta_t)
};

inline TractorTerms tractor_terms(const VehicleGeometry& geometry, double tractor_steer_rad,
                                  const CommonParameters& p) noexcept {
  TractorTerms t;
  t.v = p(kSpeed);
  t.mu = p(kLongitudinalSlip);
  t.kappa = p(kTractorSideSlip);
  t.speed = t.mu * t.v;
  t.steer_rad = tractor_steer_rad;
  const double tan_steer = std::tan(t.kappa * tractor_steer_rad);
  t.steer_rate = tan_steer / geometry.tractor_wheelbase_m;
  t.d_steer_rate = (1.0 + tan_steer * tan_steer) / geometry.tractor_wheelbase_m;
  return t;
}

// psi' = mu v / L_i (sin(eta delta_i + beta) - l / L_t tan(kappa delta_t) cos(eta delta_i + beta)).
inline TrailerTerms trailer_terms(const VehicleGeometry& geometry, double tractor_steer_rad,
                                  double trailer_steer_rad, const CommonParameters& p) noexcept {
  TrailerTerms t;
  t.v = p(kSpeed);
  t.mu = p(kLongitudinalSlip);
  t.kappa = p(kTractorSideSlip);
  t.eta = p(kTrailerSideSlip);
  t.speed = t.mu * t.v;
  t.tractor_steer_rad = tractor_steer_rad;
  t.trailer_steer_rad = trailer_steer_rad;
  t.inv_length = 1.0 / geometry.trailer_length_m;
  const double ratio = geometry.drawbar_length_m / geometry.tractor_wheelbase_m;
  const double tan_steer = std::tan(t.kappa * tractor_steer_rad);
  const double sec2_steer = 1.0 + tan_steer * tan_steer;
  const double joint = t.eta * trailer_steer_rad + p(kHitchAngle);
  const double cos_joint = std::cos(joint);
  const double sin_joint = std::sin(joint);
  t.g = sin_joint - ratio * tan_steer * cos_joint;
  t.dg_djoint = cos_joint + ratio * tan_steer * sin_joint;
  t.dg_dsteer = -ratio * cos_joint * sec2_steer;
  return t;
}

// One body's motion over an integration interval, as the closed-form RK4
// (components/ocp/rk4.hpp) takes it: the ground speed and yaw rate, constant over the interval
// (in eq. (1) they depend on the inputs, parameters and slips, never on a pose), and their
// derivatives: row 0 of d_x, d_u, d_p is d(speed), row 1 d(yaw rate), with respect to the
// view's states (zero in every pose), inputs and parameters.
template <int NX, int NU, int NP>
struct ConstantRateBody {
  int first_state = 0;  // the body's x; y and yaw follow
  double speed = 0.0;
  double yaw_rate = 0.0;
  Eigen::Matrix<double, 2, NX> d_x = Eigen::Matrix<double, 2, NX>::Zero();
  Eigen::Matrix<double, 2, NU> d_u = Eigen::Matrix<double, 2, NU>::Zero();
  Eigen::Matrix<double, 2, NP> d_p = Eigen::Matrix<double, 2, NP>::Zero();
};

// A body's speed and yaw rate with their derivatives in the common terms: d(yaw rate) with
// respect to (delta_t, delta_i), and d(speed), d(yaw rate) with respect to the common parameters.
struct BodyMotion {
  double speed = 0.0;
  double yaw_rate = 0.0;
  Eigen::Vector2d rate_steer = Eigen::Vector2d::Zero();
  CommonParameters speed_p = CommonParameters::Zero();
  CommonParameters rate_p = CommonParameters::Zero();
};

inline BodyMotion tractor_motion(const TractorTerms& t) noexcept {
  BodyMotion m;
  m.speed = t.speed;
  m.yaw_rate = t.speed * t.steer_rate;
  m.rate_steer(0) = t.speed * t.d_steer_rate * t.kappa;
  m.speed_p(kSpeed) = t.mu;
  m.speed_p(kLongitudinalSlip) = t.v;
  m.rate_p(kSpeed) = t.mu * t.steer_rate;
  m.rate_p(kLongitudinalSlip) = t.v * t.steer_rate;
  m.rate_p(kTractorSideSlip) = t.speed * t.d_steer_rate * t.steer_rad;
  return m;
}

inline BodyMotion trailer_motion(const TrailerTerms& t) noexcept {
  BodyMotion m;
  const double rate_per_g = t.speed * t.inv_length;
  m.speed = t.speed;
  m.yaw_rate = rate_per_g * t.g;
  m.rate_steer << rate_per_g * t.dg_dsteer * t.kappa, rate_per_g * t.dg_djoint * t.eta;
  m.speed_p(kSpeed) = t.mu;
  m.speed_p(kLongitudinalSlip) = t.v;
  m.rate_p(kSpeed) = t.mu * t.inv_length * t.g;
  m.rate_p(kLongitudinalSlip) = t.v * t.inv_length * t.g;
  m.rate_p(kHitchAngle) = rate_per_g * t.dg_djoint;
  m.rate_p(kTractorSideSlip) = rate_per_g * t.dg_dsteer * t.tractor_steer_rad;
  m.rate_p(kTrailerSideSlip) = rate_per_g * t.dg_djoint * t.trailer_steer_rad;
  return m;
}

// Where a steering angle enters a model view: as the input or the parameter at `index`, or not
// at all (a view without it).
struct SteerSlot {
  enum Kind { kAbsent, kInput, kParameter } kind = kAbsent;
  int index = 0;
};

// A body of a view whose parameters start with the common ones.
template <int NX, int NU, int NP>
ConstantRateBody<NX, NU, NP> constant_rate_body(int first_state, const BodyMotion& m, SteerSlot tractor_steer,
                                                SteerSlot trailer_steer) noexcept {
  ConstantRateBody<NX, NU, NP> body;
  body.first_state = first_state;
  body.speed = m.speed;
  body.yaw_rate = m.yaw_rate;
  body.d_p.row(0).template head<kCommonParameters>() = m.speed_p.transpose();
  body.d_p.row(1).template head<kCommonParameters>() = m.rate_p.transpose();
  const SteerSlot slots[2] = {tractor_steer, trailer_steer};
  for (int j = 0; j < 2; ++j) {
    if (slots[j].kind == SteerSlot::kInput) body.d_u(1, slots[j].index) = m.rate_steer(j);
    if (slots[j].kind == SteerSlot::kParameter) body.d_p(1, slots[j].index) = m.rate_steer(j);
  }
  return body;
}

// x_t' = mu v cos(theta), y_t' = mu v sin(theta), theta' = mu v tan(kappa delta_t) / L_t.
inline BodyState tractor_flow(const TractorTerms& t, const BodyState& x1) noexcept {
  return {t.speed * std::cos(x1(2)), t.speed * std::sin(x1(2)), t.speed * t.steer_rate};
}

inline BodyState trailer_flow(const TrailerTerms& t, const BodyState& x2) noexcept {
  return {t.speed * std::cos(x2(2)), t.speed * std::sin(x2(2)), t.speed * t.inv_length * t.g};
}

inline void tractor_rates(const TractorTerms& t, const BodyState& x1, BodyRates& out) noexcept {
  const double cos_yaw = std::cos(x1(2));
  const double sin_yaw = std::sin(x1(2));
  out.f << t.speed * cos_yaw, t.speed * sin_yaw, t.speed * t.steer_rate;
  out.f_x.setZero();
  out.f_x(0, 2) = -t.speed * sin_yaw;
  out.f_x(1, 2) = t.speed * cos_yaw;
  out.f_tractor_steer << 0.0, 0.0, t.speed * t.d_steer_rate * t.kappa;
  out.f_trailer_steer.setZero();
  out.f_p.setZero();
  out.f_p.col(kSpeed) << t.mu * cos_yaw, t.mu * sin_yaw, t.mu * t.steer_rate;
  out.f_p.col(kLongitudinalSlip) << t.v * cos_yaw, t.v * sin_yaw, t.v * t.steer_rate;
  out.f_p(2, kTractorSideSlip) = t.speed * t.d_steer_rate * t.steer_rad;
}

inline void trailer_rates(const TrailerTerms& t, const BodyState& x2, BodyRates& out) noexcept {
  const double cos_yaw = std::cos(x2(2));
  const double sin_yaw = std::sin(x2(2));
  const double rate_per_g = t.speed * t.inv_length;
  out.f << t.speed * cos_yaw, t.speed * sin_yaw, rate_per_g * t.g;
  out.f_x.setZero();
  out.f_x(0, 2) = -t.speed * sin_yaw;
  out.f_x(1, 2) = t.speed * cos_yaw;
  out.f_tractor_steer << 0.0, 0.0, rate_per_g * t.dg_dsteer * t.kappa;
  out.f_trailer_steer << 0.0, 0.0, rate_per_g * t.dg_djoint * t.eta;
  out.f_p.setZero();
  out.f_p.col(kSpeed) << t.mu * cos_yaw, t.mu * sin_yaw, t.mu * t.inv_length * t.g;
  out.f_p.col(kLongitudinalSlip) << t.v * cos_yaw, t.v * sin_yaw, t.v * t.inv_length * t.g;
  out.f_p(2, kHitchAngle) = rate_per_g * t.dg_djoint;
  out.f_p(2, kTractorSideSlip) = rate_per_g * t.dg_dsteer * t.tractor_steer_rad;
  out.f_p(2, kTrailerSideSlip) = rate_per_g * t.dg_djoint * t.trailer_steer_rad;
}

inline void tractor_rates(const VehicleGeometry& geometry, const BodyState& x1, double tractor_steer_rad,
                          const CommonParameters& p, BodyRates& out) noexcept {
  tractor_rates(tractor_terms(geometry, tractor_steer_rad, p), x1, out);
}

inline void trailer_rates(const VehicleGeometry& geometry, const BodyState& x2, double tractor_steer_rad,
                          double trailer_steer_rad, const CommonParameters& p, BodyRates& out) noexcept {
  trailer_rates(trailer_terms(geometry, tractor_steer_rad, trailer_steer_rad, p), x2, out);
}

}  // namespace hitch::model
