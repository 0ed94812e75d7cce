#pragma once
// What goes into the control stack and what comes out, at each of its three rates.
#include <Eigen/Core>

#include <cstdint>
#include <optional>

#include "components/control_stack/controller_set.hpp"
#include "components/lowlevel/loop_status.hpp"
#include "components/nmhe/nmhe_types.hpp"
#include "components/reference/tracking_reference.hpp"

namespace hitch::control_stack {

// One low-level sample with every channel present (the plant of hil_run delivers all four).
struct SensorSample {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double hitch_angle_rad = 0.0;
  double speed_mps = 0.0;
};

// One low-level sample where each channel may be missing (a dead sensor node, a lost CAN
// frame) or carry a non-finite or out-of-range value (a faulty sensor): such a value is
// rejected and counted (ControlStack::sensor_rejections), never averaged into the estimate.
struct SensorChannels {
  std::optional<double> delta_t_rad;
  std::optional<double> delta_i_rad;
  std::optional<double> hitch_angle_rad;
  std::optional<double> speed_mps;
  std::optional<double> pedal_position;  // the speed cascade's inner loop measurement

  static SensorChannels from(const SensorSample& s) noexcept {
    return {s.delta_t_rad, s.delta_i_rad, s.hitch_angle_rad, s.speed_mps, std::nullopt};
  }
};

// Both antennas' fixes in the local east-north frame.
struct GpsPositions {
  double tractor_x_m = 0.0;
  double tractor_y_m = 0.0;
  double trailer_x_m = 0.0;
  double trailer_y_m = 0.0;
};

// One GPS period: each antenna's fix is optional (a dropout drops its residuals in the NMHE).
struct GpsFrame {
  std::optional<nmhe::PlanarFix> tractor;
  std::optional<nmhe::PlanarFix> trailer;

  static GpsFrame from(const GpsPositions& p) noexcept {
    return {nmhe::PlanarFix{p.tractor_x_m, p.tractor_y_m}, nmhe::PlanarFix{p.trailer_x_m, p.trailer_y_m}};
  }
};

// The controllers' view of the estimate: pose (x_t, y_t, theta, x_i, y_i, psi) and the slips.
struct SlipEstimate {
  Eigen::Matrix<double, 6, 1> pose = Eigen::Matrix<double, 6, 1>::Zero();
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

struct SteeringCommands {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  // Speed: the setpoint (for a plant that takes a speed command) and the speed cascade's
  // output for a plant driven through the hydrostat's valve (paper section 4.1).
  double speed_setpoint_mps = 0.0;
  double pedal_reference = 0.0;
  double valve_voltage_v = 0.0;
  lowlevel::LoopStatus speed_status = lowlevel::LoopStatus::kOk;
};

// Where the steering references of a control sample came from.
enum class SteeringSource : std::uint8_t {
  kSolve = 0,     // this sample's real-time iteration
  kShiftedPlan,   // deadline missed: the previous plan shifted by one sample
  kExternal,      // held from outside (the supervisor's safe-stop controller); no solve ran
};

constexpr const char* to_string(SteeringSource source) noexcept {
  switch (source) {
    case SteeringSource::kSolve: return "solve";
    case SteeringSource::kShiftedPlan: return "shifted_plan";
    case SteeringSource::kExternal: return "external";
  }
  return "unknown";
}

struct ControlSample {
  SteeringReferences steering;       // what the steering loops track from now on
  SteeringSource source = SteeringSource::kSolve;
  ControllerSetKind controller = ControllerSetKind::kCooperative;
  reference::ReferenceStatus reference_status = reference::ReferenceStatus::kOk;
  double tractor_progress_m = 0.0;   // s of the closest path point to the tractor
};

// Step counters per component, for a health monitor: a counter that stops moving while the
// stack is driven is a component that stopped.
struct Heartbeats {
  std::uint64_t lowlevel_steps = 0;   // sense_step calls
  std::uint64_t estimator_ticks = 0;  // NMHE updates (gps_step calls after start)
  std::uint64_t control_samples = 0;  // control_step and control_step_overrun calls
  std::uint64_t solver_steps[ControllerSet::kMaxComponents] = {0, 0};  // of the active set
};

}  // namespace hitch::control_stack
