#pragma once
// What the moving-horizon estimator takes (one frame of measurements per tick, each channel
// present only when its sensor delivered since the last tick) and what it reports.
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <optional>

#include "components/ocp/solve_status.hpp"

namespace hitch::nmhe {

using NmheVector = Eigen::Matrix<double, 9, 1>;  // (x_t, y_t, theta, x_i, y_i, psi, mu, kappa, eta)
using NmheMatrix = Eigen::Matrix<double, 9, 9>;

struct PlanarFix {
  double x_m = 0.0;  // local east-north frame of the GPS driver
  double y_m = 0.0;
  // The receiver's own one-axis standard deviation (NMEA GST), NaN when it reports none. A fix
  // the receiver calls noisier than NmheSettings::gps_std_m is weighted by its own figure.
  double sigma_m = std::numeric_limits<double>::quiet_NaN();
};

struct MeasurementFrame {
  std::optional<PlanarFix> tractor_gps;
  std::optional<PlanarFix> trailer_gps;
  std::optional<double> speed_mps;              // wheel encoders
  std::optional<double> tractor_steering_rad;   // potentiometer, delta_t
  std::optional<double> trailer_steering_rad;   // inductive sensor, delta_i
  std::optional<double> hitch_angle_rad;        // potentiometer at RJ1, beta
};

enum class MeasurementChannel : std::uint8_t {
  kTractorGps = 0,
  kTrailerGps,
  kSpeed,
  kTractorSteering,
  kTrailerSteering,
  kHitchAngle,
};
inline constexpr int kMeasurementChannels = 6;

struct RejectionCounts {
  std::uint64_t non_finite = 0;     // NaN or Inf in a measurement
  std::uint64_t out_of_range = 0;   // outside the sensor's physical range
  std::uint64_t gps_outlier = 0;    // a fix too far from the prediction (a jump)
  std::uint64_t bad_time = 0;       // a frame whose time is not finite or not after the last one
  std::uint64_t total() const noexcept { return non_finite + out_of_range + gps_outlier + bad_time; }
};

// Ordered: when several apply, the more severe one is reported.
enum class NmheStatus : std::uint8_t {
  kOk = 0,
  kInitializing,     // no estimate yet: waiting for a valid fix of both bodies
  kBoundViolation,   // the estimate left its bounds: body separation, relative yaw (or a slip)
  kNotConverging,    // the Gauss-Newton steps stayed large for several ticks
  kSolverFailed,     // the QP failed or produced non-finite values; the prediction is reported
  kRejectedFrame,    // the frame's time was invalid: nothing was used, the last estimate stands
};

constexpr const char* to_string(NmheStatus status) noexcept {
  switch (status) {
    case NmheStatus::kOk: return "ok";
    case NmheStatus::kInitializing: return "initializing";
    case NmheStatus::kBoundViolation: return "bound_violation";
    case NmheStatus::kNotConverging: return "not_converging";
    case NmheStatus::kSolverFailed: return "solver_failed";
    case NmheStatus::kRejectedFrame: return "rejected_frame";
  }
  return "unknown";
}

struct Estimate {
  NmheStatus status = NmheStatus::kInitializing;
  double time_s = 0.0;
  NmheVector state = NmheVector::Zero();    // at the newest node of the window (the current time)
  NmheVector std_dev = NmheVector::Constant(std::numeric_limits<double>::infinity());
  // The covariance of `state` (slips as slips: the window's logit covariance mapped through
  // the logit's derivative); std_dev is the square root of its diagonal. Infinite until started.
  NmheMatrix covariance = NmheMatrix::Constant(std::numeric_limits<double>::infinity());
  double tractor_position_drms_m = std::numeric_limits<double>::infinity();  // sqrt(var x + var y)
  double trailer_position_drms_m = std::numeric_limits<double>::infinity();
  double speed_mps = 0.0;                   // the measured v in use (held between samples)
  double hitch_angle_rad = 0.0;             // the measured beta in use
  double tractor_steering_rad = 0.0;        // estimated delta_t of the newest interval
  double trailer_steering_rad = 0.0;        // estimated delta_i of the newest interval
  double tractor_fix_age_s = std::numeric_limits<double>::infinity();  // since the last accepted fix
  double trailer_fix_age_s = std::numeric_limits<double>::infinity();
  bool dead_reckoning = false;              // a body has had no accepted fix for dead_reckoning_after_s
  bool gps_outlier_rejected = false;        // a fix of this frame was rejected as a jump
  bool measurement_rejected = false;        // any measurement of this frame was rejected
  bool kappa_excited = false;               // |delta_t| in the window is large enough to observe kappa
  RejectionCounts rejected_this_frame;
  RejectionCounts rejected_total;
  ocp::SolveStatus qp_status = ocp::SolveStatus::kSuccess;
  double step_norm = 0.0;                   // max-norm of the last Gauss-Newton step
  int qp_iterations = 0;                    // IPM iterations of the last update's QP
  // The arrival cost was reset this tick: its covariance was not finite and symmetric positive
  // definite, or the QP failed (a singular KKT system, non-finite data). The prior restarts
  // from the start covariance around the last finite estimate; prior_resets counts them.
  bool prior_reset = false;
  std::uint64_t prior_resets = 0;
};

}  // namespace hitch::nmhe
