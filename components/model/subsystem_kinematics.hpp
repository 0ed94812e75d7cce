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
