#pragma once
// Steering actuators. Two sources of evidence:
//  - the ECU's own report (SupervisorInputs::actuators, when present): its fault state,
//    persisting node_fault_s, is an actuator fault; its holding state (no command for 200 ms)
//    is actuator_holding; its feedback older than feedback_max_age_s is a lost message that
//    also pauses the response test below for that axle;
//  - the response test, which needs nothing of the ECU (a cylinder can freeze while its node
//    still says "active"): the command in force is passed through a model of a healthy
//    actuator (a first-order lag of response_lag_s, rate-limited at the axle's rate), both the
//    model and the measurement through the supervisor's measurement low-pass, and the residual
//    |measured - expected| beyond allowance_rad is integrated (a CUSUM: it never goes below 0);
//    a sum over alarm_rad_s is the fault. A healthy actuator follows the model to within the
//    1-degree sensor's quantisation, so the sum stays at 0; a stuck one leaves the model as soon
//    as the command moves away from it, whatever the noise does (the old "steering does not
//    move" timer was restarted by the quantisation noise and was too slow for the 1 s budget).
// A stuck steering sensor looks the same from here: both are reported, as actuator_mismatch
// and as sensor_stuck, and both stop the vehicle. Off while CAN measurements are held (a lost
// message is the CAN monitor's fault, and must not latch this), restarted from the measurement
// after it; the residual is integrated only on fresh readings (fresh_age_s: a frame or two
// late is a held value). In STOPPED the nodes are disabled and hold wherever they are: the
// model holds too, and a steering sensor that froze during the stop is still seen.
#include <array>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"

namespace hitch::supervisor {

class ActuatorMonitor {
 public:
  ActuatorMonitor(const ActuatorMonitorConfig& config, double measurement_filter_s) noexcept
      : config_(config), filter_s_(measurement_filter_s) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

  // The response test's integrated residual of an axle (rad s), for tests and telemetry.
  double residual_sum_rad_s(Body axle) const noexcept { return axles_[static_cast<std::size_t>(axle)].sum_rad_s; }
  // The allowance the sensor's own noise adds (rad), for tests and telemetry.
  double noise_allowance_rad(Body axle) const noexcept;

 private:
  void node_reports(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out,
                    std::array<bool, kBodies>& paused) noexcept;
  void response_test(std::size_t axle, double measured_rad, double command_rad, bool fresh,
                     const MonitorContext& ctx, FaultReporter& out) noexcept;
  void track_noise(std::size_t axle, double raw_rad, double dt_s) noexcept;

  struct Axle {
    bool running = false;
    double expected_rad = 0.0;           // the healthy actuator's angle
    double expected_filtered_rad = 0.0;  // ... through the measurement low-pass
    double sum_rad_s = 0.0;
    double lagged_rate_rad_per_s = 0.0;  // the model's slew rate through the valve's lag
  };
  // A steering reading's tick-to-tick deviation: the mean of half its squared change, quick to
  // rise (0.2 s) and slow to fall (2 s), so a burst of noise widens the allowance at once and a
  // lull between draws does not narrow it.
  struct Noise {
    double last_rad = 0.0;
    bool seen = false;
    double variance_rad2 = 0.0;
  };
  ActuatorMonitorConfig config_;
  double filter_s_ = 0.1;
  std::array<Axle, kBodies> axles_{};
  std::array<Noise, kBodies> noise_{};
  std::array<double, kActuators> node_fault_since_s_{};
  std::array<bool, kActuators> node_fault_{};
};

}  // namespace hitch::supervisor
