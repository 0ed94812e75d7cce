#pragma once
// Steering actuators: the measured steering (low-passed) far from the command in force, while
// the steering does not move, is an actuator fault (latching by default). A healthy actuator
// far from its command moves (rate-limited at 40 deg/s in the HIL plant), which restarts the
// timer; a stuck one does not. A stuck steering sensor looks the same from here: both are
// reported, as actuator_mismatch and as sensor_stuck, and both stop the vehicle. Off while CAN
// measurements are held (a lost message is the CAN monitor's fault, and must not latch this).
// Where the actuator's ECU reports itself (SupervisorInputs::actuators): its fault state is an
// actuator fault at once, its holding state (no command for 200 ms) actuator_holding, and its
// feedback older than feedback_max_age_s a lost message that also pauses the response test.
#include <array>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"

namespace hitch::supervisor {

class ActuatorMonitor {
 public:
  explicit ActuatorMonitor(const ActuatorMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  // The ECUs' own reports; true when one reported a fault this tick.
  bool node_reports(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out,
                    std::array<bool, kBodies>& feedback_lost) noexcept;

  struct Axle {
    bool holding = false;
    double since_s = 0.0;
    double reference_rad = 0.0;  // measured steering when the timer (re)started
  };
  ActuatorMonitorConfig config_;
  std::array<Axle, kBodies> axles_{};
};

}  // namespace hitch::supervisor
