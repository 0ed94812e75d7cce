#include "components/control_stack/slip_ekf.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "components/model/tractor_trailer_model.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::control_stack {
namespace {

using Vector9 = Eigen::Matrix<double, 9, 1>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
constexpr int kMeasurements = 5;  // tractor x, y; trailer x, y; beta = theta - psi
using MeasurementVector = Eigen::Matrix<double, kMeasurements, 1>;
using MeasurementJacobian = Eigen::Matrix<double, kMeasurements, 9>;

double wrap_angle(double a) noexcept { return std::remainder(a, 2.0 * 3.14159265358979323846); }

}  // namespace

SlipEkf::SlipEkf(const SlipEkfConfig& config) : config_(config) {}

EkfStatus SlipEkf::initialise(const GpsPositions& fix, double tractor_yaw_rad, double trailer_yaw_rad) noexcept {
  if (!std::isfinite(fix.tractor_x_m + fix.tractor_y_m + fix.trailer_x_m + fix.trailer_y_m + tractor_yaw_rad +
                     trailer_yaw_rad)) {
    return EkfStatus::kNonFiniteInput;
  }
  z_ << fix.tractor_x_m, fix.tractor_y_m, tractor_yaw_rad, fix.trailer_x_m, fix.trailer_y_m, trailer_yaw_rad,
      config_.initial_mu, config_.initial_kappa, config_.initial_eta;
  Vector9 sigma;
  const double sp = config_.initial_position_sigma_m;
  const double sy = config_.initial_yaw_sigma_rad;
  const double ss = config_.initial_slip_sigma;
  sigma << sp, sp, sy, sp, sp, sy, ss, ss, ss;
  p_ = sigma.array().square().matrix().asDiagonal();
  initialised_ = true;
  estimate_.pose = z_.head<6>();
  estimate_.mu = z_(6);
  estimate_.kappa = z_(7);
  estimate_.eta = z_(8);
  return EkfStatus::kOk;
}

EkfStatus SlipEkf::update(const EkfInputs& in, const GpsPositions& fix, double dt_s) noexcept {
  if (!initialised_) return EkfStatus::kNotInitialised;
  if (!std::isfinite(in.delta_t_rad + in.delta_i_rad + in.speed_mps + in.hitch_angle_rad + fix.tractor_x_m +
                     fix.tractor_y_m + fix.trailer_x_m + fix.trailer_y_m + dt_s) ||
      dt_s <= 0.0) {
    return EkfStatus::kNonFiniteInput;
  }
  using Model = model::TractorTrailerModel;
  const Model model(config_.geometry);
  const ocp::Rk4Integrator<Model> integrator(model, dt_s, 1);
  const Model::Input u(in.delta_t_rad, in.delta_i_rad);
  Model::Parameters p;
  p << in.speed_mps, in.hitch_angle_rad, z_(6), z_(7), z_(8);
  Model::State next;
  Model::StateJacobian a;
  Model::InputJacobian b;
  Model::ParameterJacobian c;
  integrator.step_with_sensitivities(z_.head<6>(), u, p, next, a, b, c);

  Matrix9 f = Matrix9::Identity();
  f.topLeftCorner<6, 6>() = a;
  f.topRightCorner<6, 3>() = c.rightCols<3>();  // d/d(mu, kappa, eta)
  Vector9 q;
  const double qp = config_.position_process_sigma * config_.position_process_sigma * dt_s;
  const double qy = config_.yaw_process_sigma * config_.yaw_process_sigma * dt_s;
  const double qs = config_.slip_process_sigma * config_.slip_process_sigma * dt_s;
  q << qp, qp, qy, qp, qp, qy, qs, qs, qs;
  z_.head<6>() = next;
  p_ = f * p_ * f.transpose();
  p_.diagonal() += q;

  MeasurementVector residual;
  residual << fix.tractor_x_m - z_(0), fix.tractor_y_m - z_(1), fix.trailer_x_m - z_(3), fix.trailer_y_m - z_(4),
      wrap_angle(in.hitch_angle_rad - (z_(2) - z_(5)));
  MeasurementJacobian h = MeasurementJacobian::Zero();
  h(0, 0) = 1.0;
  h(1, 1) = 1.0;
  h(2, 3) = 1.0;
  h(3, 4) = 1.0;
  h(4, 2) = 1.0;
  h(4, 5) = -1.0;
  Eigen::Matrix<double, kMeasurements, 1> r;
  const double rp = config_.position_sigma_m * config_.position_sigma_m;
  r << rp, rp, rp, rp, config_.hitch_angle_sigma_rad * config_.hitch_angle_sigma_rad;
  Eigen::Matrix<double, kMeasurements, kMeasurements> s = h * p_ * h.transpose();
  s.diagonal() += r;
  // K = P H^T S^-1, from the symmetric positive definite S: K^T = S^-1 (H P).
  const Eigen::Matrix<double, 9, kMeasurements> gain = s.ldlt().solve(h * p_).transpose();
  z_ += gain * residual;
  // Joseph form keeps the covariance symmetric and positive semi-definite.
  const Matrix9 i_kh = Matrix9::Identity() - gain * h;
  p_ = i_kh * p_ * i_kh.transpose() + gain * r.asDiagonal() * gain.transpose();
  for (int i = 6; i < 9; ++i) z_(i) = std::clamp(z_(i), model::kSlipMin, model::kSlipMax);

  estimate_.pose = z_.head<6>();
  estimate_.mu = z_(6);
  estimate_.kappa = z_(7);
  estimate_.eta = z_(8);
  return EkfStatus::kOk;
}

double SlipEkf::sigma(int i) const noexcept { return i >= 0 && i < 9 ? std::sqrt(p_(i, i)) : 0.0; }

}  // namespace hitch::control_stack
