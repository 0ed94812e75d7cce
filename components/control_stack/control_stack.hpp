#pragma once
// The control path of one vehicle, wired: estimator -> reference -> controller set -> low-level
// loops (ARCHITECTURE.md). Three rates, each one call:
//   sense_step   (every low-level sample, 100 Hz): measured steering, hitch angle, speed (and
//                pedal position) in; each accepted value joins the estimator's window; the PI
//                steering loops track the steering references and the speed cascade the speed
//                setpoint, and their commands come back;
//   gps_step     (every GPS period, 20 Hz, also when no fix arrived): one NMHE tick
//                (components/nmhe, paper eq. 11) with the period's fixes (each antenna optional)
//                and the mean of the low-level samples since the last tick (sensor_window.hpp);
//   control_step (every control sample, 5 Hz, paper section 4): the reference for each shooting
//                node from the estimate, then the active controller set's real-time iteration,
//                whose first inputs become the steering loops' references.
// The supervisor's handles: select() switches the controller set (all three are built in
// create()), control_step_overrun() applies the previous plan shifted when a result came too
// late, hold_references() drives the steering loops from outside (safe stop) without the NMPC.
// Everything is sized in create(); after start() no call allocates, throws or locks.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "components/control_stack/controller_set.hpp"
#include "components/control_stack/sensor_window.hpp"
#include "components/control_stack/stack_types.hpp"
#include "components/lowlevel/speed_cascade.hpp"
#include "components/lowlevel/steering_loop.hpp"
#include "components/nmhe/moving_horizon_estimator.hpp"
#include "components/reference/tracking_reference.hpp"

namespace hitch::control_stack {

// The speed cascade of components/lowlevel tuned for the hydrostat of its tests (speed lag 1 s,
// pedal lag 0.1 s; each integral gain cancels its lag), at the given sample time.
lowlevel::SpeedCascadeConfig default_speed_cascade(double sample_s);

// PI steering loop on an actuator that follows its position command with a 0.1 s lag:
// ki = kp / lag cancels the actuator's pole (as in components/lowlevel's tests), so the loop
// settles with a time constant of lag / kp = 0.05 s, well inside the 0.2 s control sample.
lowlevel::SteeringLoopConfig default_steering_loop(double limit_rad, double sample_s);

// The NMHE's settings in the loop: its defaults with the arrival cost's random walks tightened
// to what the kinematic model actually leaves out here. The position walk (0.01 m/sqrt(s)) is
// the wheel-speed noise integrated (0.05 m/s per sample, averaged over five samples); the yaw
// walk (0.005 rad/sqrt(s)) the hitch angle's 1-degree quantization through psi'; the slip walk
// (0.02/sqrt(s)) lets a slip patch be followed within seconds. With the NMHE's defaults
// (0.05 m, 0.02 rad) the window forgets too fast: the yaw rides on one window's fixes,
// 1.3 deg RMS instead of 0.3 (docs/results.md).
nmhe::NmheSettings loop_estimator_settings();

// Where the hitch-angle sensor and the trailer's steering joint sit, i.e. what the measured
// beta and delta_i mean for eq. (1) (the evidence is in sdd.md, "Trailer geometry").
enum class TrailerJoints : std::uint8_t {
  // eq. (1) read literally: beta is tractor minus trailer heading and delta_i turns the trailer
  // (psi' grows with eta delta_i). The nominal-model tests.
  kPaperModel,
  // The vehicle (and the rich HIL plant): beta at RJ1 is tractor minus drawbar heading, delta_i
  // at RJ2 turns the trailer against the drawbar. The trailer axle then runs along the
  // drawbar heading plus eta delta_i, and that track heading chi obeys eq. (1) with
  // beta + eta delta_i replaced by beta - eta delta_i: the estimator gets -delta_i as its
  // trailer input and estimates chi as psi.
  kDrawbar,
};

struct ControlStackConfig {
  ControllerSetKind controller = ControllerSetKind::kCooperative;  // the set active after start()
  TrailerJoints trailer_joints = TrailerJoints::kDrawbar;
  reference::ReferenceMode reference_mode = reference::ReferenceMode::kPreview;
  double planned_speed_mps = 1.0;
  nmpc::NmpcConfig nmpc{};
  nmhe::NmheSettings estimator = loop_estimator_settings();
  // Start of the estimate (start()): the slips before any data, with their standard deviation,
  // and the yaw's deviation around the path heading the vehicle starts aligned with.
  double initial_slip = 0.95;
  double initial_slip_std = 0.2;
  double initial_yaw_std_rad = 0.1;
  double lowlevel_sample_s = 0.01;
  double speed_filter_s = 0.5;  // low-pass of the wheel speed the NMPC predicts with
  // The NMPC predicts, and the preview spaces its nodes, at least at this wheel speed (see
  // load_nodes): below about 0.7 m/s the 3 s horizon got too short and the loop oscillated.
  double min_planning_speed_mps = 0.8;
  std::optional<lowlevel::SpeedCascadeConfig> speed_cascade;  // default_speed_cascade(lowlevel_sample_s)
};

class ControlStack {
 public:
  // Null and `error` set on an unusable configuration.
  static std::unique_ptr<ControlStack> create(const reference::Path& path, const ControlStackConfig& config,
                                              std::string& error);

  // Engages on the first fix of both antennas: yaw from the path heading at the tractor's
  // closest point (the vehicle starts aligned with the path), the trailer's from it minus the
  // measured hitch angle. Not started (kInitializing) without both fixes and a hitch angle.
  nmhe::NmheStatus start(const GpsFrame& fix, const SensorChannels& sample) noexcept;
  nmhe::NmheStatus start(const GpsPositions& fix, const SensorSample& sample) noexcept {
    return start(GpsFrame::from(fix), SensorChannels::from(sample));
  }

  SteeringCommands sense_step(const SensorChannels& sample) noexcept;
  SteeringCommands sense_step(const SensorSample& sample) noexcept { return sense_step(SensorChannels::from(sample)); }
  // dt_s: time since the last GPS period (the NMHE's interval).
  nmhe::NmheStatus gps_step(const GpsFrame& fix, double dt_s) noexcept;
  nmhe::NmheStatus gps_step(const GpsPositions& fix, double dt_s) noexcept { return gps_step(GpsFrame::from(fix), dt_s); }

  ControlSample control_step(const ocp::SolverClock* timing_clock) noexcept;
  // The solve runs as in control_step (its plan is the next sample's fallback) but its result
  // came too late: the steering loops get the previous plan shifted by one sample instead.
  ControlSample control_step_overrun(const ocp::SolverClock* timing_clock) noexcept;

  // Switches the controller set; the new one is warm-started (reset) from the current estimate
  // and the measured steering. No-op for the active set.
  ocp::SolveStatus select(ControllerSetKind kind) noexcept;
  ControllerSetKind active_controller() const noexcept { return active_; }

  // The steering loops track these until release_references(); control_step runs no solve meanwhile.
  void hold_references(const SteeringReferences& references) noexcept;
  // Back to the NMPC: the active set is warm-started from the current estimate.
  ocp::SolveStatus release_references() noexcept;
  bool references_held() const noexcept { return held_; }

  void set_speed_setpoint(double speed_mps) noexcept { speed_setpoint_mps_ = speed_mps; }

  const SlipEstimate& estimate() const noexcept { return view_; }
  const nmhe::Estimate& estimator_estimate() const noexcept { return estimator_->estimate(); }
  const nmhe::MovingHorizonEstimator& estimator() const noexcept { return *estimator_; }
  const SensorHealth& sensor_health() const noexcept { return window_.health(); }
  const ControllerSet& controllers() const noexcept { return *sets_[index(active_)]; }
  const ControllerSet& controllers(ControllerSetKind kind) const noexcept { return *sets_[index(kind)]; }
  Heartbeats heartbeats() const noexcept;
  double filtered_speed_mps() const noexcept { return filtered_speed_mps_; }
  const SteeringReferences& steering_references() const noexcept { return references_; }
  // The tractor's and the trailer's path point per shooting node of the last control sample.
  std::span<const reference::PathPoint> tractor_nodes() const noexcept { return tractor_nodes_; }
  std::span<const reference::PathPoint> trailer_nodes() const noexcept { return trailer_nodes_; }

 private:
  static std::size_t index(ControllerSetKind kind) noexcept { return static_cast<std::size_t>(kind); }
  // What create() builds, each part checking its own configuration, before the stack exists.
  struct Parts {
    std::array<std::unique_ptr<ControllerSet>, 3> sets;
    std::unique_ptr<lowlevel::SteeringLoop> tractor_loop;
    std::unique_ptr<lowlevel::SteeringLoop> trailer_loop;
    std::unique_ptr<lowlevel::SpeedCascade> speed_cascade;
    std::unique_ptr<nmhe::MovingHorizonEstimator> estimator;
    std::unique_ptr<reference::TrackingReference> reference;
  };
  ControlStack(const reference::Path& path, const ControlStackConfig& config, Parts parts);
  ControllerSet& active() noexcept { return *sets_[index(active_)]; }
  void publish_view() noexcept;
  bool drawbar() const noexcept { return config_.trailer_joints == TrailerJoints::kDrawbar; }
  // The measured trailer steering as the estimator's eq. (1) input (TrailerJoints).
  std::optional<double> estimator_trailer_steering(std::optional<double> delta_i_rad) const noexcept {
    if (delta_i_rad && drawbar()) return -*delta_i_rad;
    return delta_i_rad;
  }
  reference::ReferenceStatus load_nodes() noexcept;
  ControlSample run_sample(const ocp::SolverClock* timing_clock, bool overrun) noexcept;

  const reference::Path& path_;
  ControlStackConfig config_;
  std::array<std::unique_ptr<ControllerSet>, 3> sets_;
  ControllerSetKind active_;
  std::unique_ptr<nmhe::MovingHorizonEstimator> estimator_;
  SensorWindow window_;
  std::unique_ptr<reference::TrackingReference> reference_;
  std::unique_ptr<lowlevel::SteeringLoop> tractor_loop_;
  std::unique_ptr<lowlevel::SteeringLoop> trailer_loop_;
  std::unique_ptr<lowlevel::SpeedCascade> speed_cascade_;
  std::vector<reference::PathPoint> tractor_nodes_;
  std::vector<reference::PathPoint> trailer_nodes_;
  SlipEstimate view_;
  nmpc::MeasuredSteering measured_steering_{};
  double filtered_speed_mps_ = 0.0;
  double speed_setpoint_mps_ = 0.0;
  double time_s_ = 0.0;
  bool started_ = false;
  bool held_ = false;
  SteeringReferences references_{};
  double tractor_progress_m_ = 0.0;
  std::uint64_t lowlevel_steps_ = 0;
  std::uint64_t estimator_ticks_ = 0;
  std::uint64_t control_samples_ = 0;
};

}  // namespace hitch::control_stack
