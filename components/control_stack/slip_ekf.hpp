#pragma once
// The state and slip estimate the controllers need, from the paper's sensors: an extended
// Kalman filter over z = (x_t, y_t, theta, x_i, y_i, psi, mu, kappa, eta), predicted with the
// RK4 discretisation of eq. (1) (exact sensitivities, components/ocp/rk4.hpp) and corrected with
// both GPS positions and the hitch angle read as beta = theta - psi.
//
// It is the interim estimator of the control stack until the NMHE (components/nmhe, eq. 11)
// lands: same inputs, same outputs, the paper's measurement standard deviations (positions
// 0.03 m, beta 0.0175 rad) and slip bounds [0.25, 1]. The slips are random walks; a slip that the
// motion does not excite (kappa while delta_t is about 0, on a straight line) gets no correction
// and its variance grows, so its estimate stays where it was: that is the observability limit
// showing, not a fault.
// Sized at construction; update() never allocates.
#include <Eigen/Core>

#include "components/model/vehicle_parameters.hpp"

namespace hitch::control_stack {

struct SlipEstimate {
  Eigen::Matrix<double, 6, 1> pose = Eigen::Matrix<double, 6, 1>::Zero();
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

struct SlipEkfConfig {
  model::VehicleGeometry geometry{};
  double position_sigma_m = 0.03;      // paper V_y
  double hitch_angle_sigma_rad = 0.0175;
  double initial_position_sigma_m = 0.05;
  double initial_yaw_sigma_rad = 0.2;
  double initial_slip_sigma = 0.2;
  double position_process_sigma = 0.02;  // per sqrt(s): what eq. (1) leaves out
  double yaw_process_sigma = 0.02;
  double slip_process_sigma = 0.03;
  double initial_mu = 1.0;               // the estimator's guess before any data (no slip)
  double initial_kappa = 1.0;
  double initial_eta = 1.0;
};

struct EkfInputs {
  double delta_t_rad = 0.0;    // measured steering over the prediction interval
  double delta_i_rad = 0.0;
  double speed_mps = 0.0;      // measured wheel speed over the interval
  double hitch_angle_rad = 0.0;
};

struct GpsPositions {
  double tractor_x_m = 0.0;
  double tractor_y_m = 0.0;
  double trailer_x_m = 0.0;
  double trailer_y_m = 0.0;
};

enum class EkfStatus : std::uint8_t { kOk = 0, kNonFiniteInput, kNotInitialised };

class SlipEkf {
 public:
  explicit SlipEkf(const SlipEkfConfig& config);

  // The first fix, with the yaw the vehicle is known to start with (aligned with the path).
  EkfStatus initialise(const GpsPositions& fix, double tractor_yaw_rad, double trailer_yaw_rad) noexcept;
  // Predict over dt_s with the inputs, then correct with the fix. Non-finite data: nothing changes.
  EkfStatus update(const EkfInputs& inputs, const GpsPositions& fix, double dt_s) noexcept;

  const SlipEstimate& estimate() const noexcept { return estimate_; }
  // Standard deviation of estimate component i (0..8) from the covariance.
  double sigma(int i) const noexcept;
  bool initialised() const noexcept { return initialised_; }

 private:
  SlipEkfConfig config_;
  Eigen::Matrix<double, 9, 1> z_ = Eigen::Matrix<double, 9, 1>::Zero();
  Eigen::Matrix<double, 9, 9> p_ = Eigen::Matrix<double, 9, 9>::Zero();
  SlipEstimate estimate_;
  bool initialised_ = false;
};

}  // namespace hitch::control_stack
