#pragma once
// Stuck sensors: a measurement compared with what the estimate (or the command) says it
// should read. Two tests per signal:
//  - residual: hitch angle against what the estimate implies it reads (HitchGeometry: theta -
//    psi + eta delta_i at the drawbar's RJ1, theta - psi in eq. 1's model); speed against the estimate's ground speed (the finite
//    difference of the estimated tractor position over ground_speed_window_s, which comes from
//    GPS, not from the encoder), allowing for slip. Off while dead-reckoning (the estimate then
//    integrates the very speed under test) or while the estimate is invalid.
//  - frozen: the raw reading has not changed at all while what it measures moved away from it
//    (the implied hitch angle by frozen_angle_rad, the commanded speed by frozen_speed_mps) and
//    stayed away for frozen_min_s: a noisy sensor never repeats a value, a stuck one does.
//  - predicted (hitch angle): the raw reading has not changed while the kinematic model,
//    integrated from the frozen reading with the estimated tractor yaw increments, the trailer's
//    yaw rate of eq. 1 and the measured trailer steering, moved frozen_model_angle_rad away
//    from it for frozen_model_min_s. The model needs no estimated trailer heading, whose bias
//    (degrees on an arc, with the slip estimate) the two tests above must allow for.
// All are off while CAN measurements are held (a lost message is the CAN monitor's fault);
// the frozen test remembers the frozen reading across the hold.
#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"
#include "supervisor/monitors/timing.hpp"

namespace hitch::supervisor {

class StuckSensorMonitor {
 public:
  explicit StuckSensorMonitor(const StuckSensorMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  struct Frozen {
    bool seen = false;
    double reading = 0.0;
    double reference_at_change = 0.0;  // what the reading should follow, when it last changed
    bool away = false;                 // the reference is more than threshold away
    double away_since_s = 0.0;
    // How far what it follows moved away, once it has been away for min_s with the reading
    // frozen; 0 otherwise.
    double update(double reading_now, double reference, double t_s, double min_s, double threshold) noexcept;
  };
  // The hitch angle the model predicts from where the reading froze.
  struct HitchPrediction {
    bool anchored = false;
    double reading = 0.0;         // the frozen reading it starts from
    double predicted_rad = 0.0;   // the model since the reading last changed
    double tractor_yaw_rad = 0.0;       // the estimate's, at the previous tick
    double trailer_steering_rad = 0.0;  // the filtered measurement, at the previous tick
    Persistence away;
  };
  // How far the prediction is from the frozen reading (0 when it cannot judge).
  // The model's change of the hitch angle over one tick, from hitch_rad.
  double hitch_step_rad(double hitch_rad, const SupervisorInputs& in, const MonitorContext& ctx,
                        double tractor_yaw_step_rad, double steering_step_rad) const noexcept;
  double predict_hitch(const SupervisorInputs& in, const MonitorContext& ctx, bool hitch_usable) noexcept;
  void evaluate_speed_residual(const SupervisorInputs& in, const MonitorContext& ctx, bool usable) noexcept;

  StuckSensorMonitorConfig config_;
  Persistence hitch_residual_;
  Frozen hitch_frozen_;             // against the implied angle with the estimated eta
  Frozen hitch_frozen_mechanical_;  // against theta - psi + delta_i (drawbar geometry)
  HitchPrediction hitch_prediction_;
  Frozen speed_frozen_;
  // Speed residual over windows of the estimated tractor position.
  bool anchored_ = false;
  double anchor_s_ = 0.0;
  double anchor_x_m_ = 0.0;
  double anchor_y_m_ = 0.0;
  double distance_measured_m_ = 0.0;  // integral of |measured speed| since the anchor
  bool speed_residual_high_ = false;  // the last window's verdict
  double speed_residual_mps_ = 0.0;
  double speed_residual_limit_mps_ = 0.0;
  Persistence speed_residual_;
};

}  // namespace hitch::supervisor
