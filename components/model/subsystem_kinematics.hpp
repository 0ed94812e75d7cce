#pragma once
// The two halves of paper eq. (1) and their analytic derivatives. The model is decoupled: the
// tractor's rates depend on (x1, delta_t), the trailer's on (x2, delta_t, delta_i); every model
// view (tractor_trailer_model.hpp, subsystem_models.hpp) is assembled from these two.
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

// x_t' = mu v cos(theta), y_t' = mu v sin(theta), theta' = mu v tan(kappa delta_t) / L_t.
inline void tractor_rates(const VehicleGeometry& geometry, const BodyState& x1, double tractor_steer_rad,
                          const CommonParameters& p, BodyRates& out) noexcept {
  const double v = p(kSpeed);
  const double mu = p(kLongitudinalSlip);
  const double kappa = p(kTractorSideSlip);
  const double speed = mu * v;
  const double lt = geometry.tractor_wheelbase_m;
  const double cos_yaw = std::cos(x1(2));
  const double sin_yaw = std::sin(x1(2));
  const double tan_steer = std::tan(kappa * tractor_steer_rad);
  const double sec2_steer = 1.0 + tan_steer * tan_steer;

  out.f << speed * cos_yaw, speed * sin_yaw, speed * tan_steer / lt;
  out.f_x.setZero();
  out.f_x(0, 2) = -speed * sin_yaw;
  out.f_x(1, 2) = speed * cos_yaw;
  out.f_tractor_steer << 0.0, 0.0, speed / lt * sec2_steer * kappa;
  out.f_trailer_steer.setZero();
  out.f_p.setZero();
  out.f_p.col(kSpeed) << mu * cos_yaw, mu * sin_yaw, mu * tan_steer / lt;
  out.f_p.col(kLongitudinalSlip) << v * cos_yaw, v * sin_yaw, v * tan_steer / lt;
  out.f_p(2, kTractorSideSlip) = speed / lt * sec2_steer * tractor_steer_rad;
}

// x_i' = mu v cos(psi), y_i' = mu v sin(psi),
// psi' = mu v / L_i (sin(eta delta_i + beta) - l / L_t tan(kappa delta_t) cos(eta delta_i + beta)).
inline void trailer_rates(const VehicleGeometry& geometry, const BodyState& x2, double tractor_steer_rad,
                          double trailer_steer_rad, const CommonParameters& p, BodyRates& out) noexcept {
  const double v = p(kSpeed);
  const double mu = p(kLongitudinalSlip);
  const double kappa = p(kTractorSideSlip);
  const double eta = p(kTrailerSideSlip);
  const double speed = mu * v;
  const double li = geometry.trailer_length_m;
  const double ratio = geometry.drawbar_length_m / geometry.tractor_wheelbase_m;
  const double cos_yaw = std::cos(x2(2));
  const double sin_yaw = std::sin(x2(2));
  const double tan_steer = std::tan(kappa * tractor_steer_rad);
  const double sec2_steer = 1.0 + tan_steer * tan_steer;
  const double joint = eta * trailer_steer_rad + p(kHitchAngle);
  const double cos_joint = std::cos(joint);
  const double sin_joint = std::sin(joint);
  const double g = sin_joint - ratio * tan_steer * cos_joint;
  const double dg_djoint = cos_joint + ratio * tan_steer * sin_joint;
  const double dg_dtan = -ratio * cos_joint;

  out.f << speed * cos_yaw, speed * sin_yaw, speed / li * g;
  out.f_x.setZero();
  out.f_x(0, 2) = -speed * sin_yaw;
  out.f_x(1, 2) = speed * cos_yaw;
  out.f_tractor_steer << 0.0, 0.0, speed / li * dg_dtan * sec2_steer * kappa;
  out.f_trailer_steer << 0.0, 0.0, speed / li * dg_djoint * eta;
  out.f_p.setZero();
  out.f_p.col(kSpeed) << mu * cos_yaw, mu * sin_yaw, mu / li * g;
  out.f_p.col(kLongitudinalSlip) << v * cos_yaw, v * sin_yaw, v / li * g;
  out.f_p(2, kHitchAngle) = speed / li * dg_djoint;
  out.f_p(2, kTractorSideSlip) = speed / li * dg_dtan * sec2_steer * tractor_steer_rad;
  out.f_p(2, kTrailerSideSlip) = speed / li * dg_djoint * trailer_steer_rad;
}

}  // namespace hitch::model
