#pragma once
// The control path of one vehicle, wired: estimator -> reference -> controller set -> low-level
// steering loops (ARCHITECTURE.md). Three rates, each one call:
//   sense_step   (every low-level sample, 100 Hz): measured steering, hitch angle and speed in;
//                the PI steering loops (components/lowlevel) track the NMPC's references and
//                return the actuator commands;
//   gps_step     (every fix, 20 Hz): the estimator predicts over the interval with the averaged
//                measurements since the last fix and corrects with both antennas;
//   control_step (every control sample, 5 Hz, paper section 4): the reference for each shooting
//                node from the estimate, then the controller set's real-time iteration, whose
//                first inputs become the steering loops' references.
// Everything is sized in create(); the three steps never allocate, throw or lock.
#include <memory>
#include <string>
#include <vector>

#include "components/control_stack/controller_set.hpp"
#include "components/control_stack/slip_ekf.hpp"
#include "components/lowlevel/steering_loop.hpp"
#include "components/reference/tracking_reference.hpp"

namespace hitch::control_stack {

struct ControlStackConfig {
  ControllerSetKind controller = ControllerSetKind::kCooperative;
  reference::ReferenceMode reference_mode = reference::ReferenceMode::kPreview;
  double planned_speed_mps = 1.0;
  nmpc::NmpcConfig nmpc{};
  SlipEkfConfig estimator{};
  double lowlevel_sample_s = 0.01;
  double speed_filter_s = 0.5;  // low-pass of the wheel speed the NMPC predicts with
};

struct SensorSample {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double hitch_angle_rad = 0.0;
  double speed_mps = 0.0;
};

struct SteeringCommands {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
};

struct ControlSample {
  SteeringReferences steering;       // the controller set's output
  reference::ReferenceStatus reference_status = reference::ReferenceStatus::kOk;
  double tractor_progress_m = 0.0;   // s of the closest path point to the tractor
};

class ControlStack {
 public:
  // Null and `error` set on an unusable configuration.
  static std::unique_ptr<ControlStack> create(const reference::Path& path, const ControlStackConfig& config,
                                              std::string& error);

  // Engages on the first fix: yaw from the path heading at the tractor's closest point (the
  // vehicle starts aligned with the path), the trailer's from it minus the measured hitch angle.
  EkfStatus start(const GpsPositions& fix, const SensorSample& sample) noexcept;

  SteeringCommands sense_step(const SensorSample& sample) noexcept;
  EkfStatus gps_step(const GpsPositions& fix, double dt_s) noexcept;
  ControlSample control_step(const ocp::SolverClock* timing_clock) noexcept;

  const SlipEstimate& estimate() const noexcept { return estimator_.estimate(); }
  const SlipEkf& estimator() const noexcept { return estimator_; }
  const ControllerSet& controllers() const noexcept { return *controllers_; }
  double filtered_speed_mps() const noexcept { return filtered_speed_mps_; }
  const SteeringReferences& steering_references() const noexcept { return references_; }

 private:
  ControlStack(const reference::Path& path, const ControlStackConfig& config,
               std::unique_ptr<ControllerSet> controllers);
  void load_nodes() noexcept;

  const reference::Path& path_;
  ControlStackConfig config_;
  std::unique_ptr<ControllerSet> controllers_;
  SlipEkf estimator_;
  reference::TrackingReference reference_;
  lowlevel::SteeringLoop tractor_loop_;
  lowlevel::SteeringLoop trailer_loop_;
  std::vector<reference::PathPoint> tractor_nodes_;
  std::vector<reference::PathPoint> trailer_nodes_;
  SensorSample last_sample_{};
  SensorSample sum_since_fix_{};
  int samples_since_fix_ = 0;
  double filtered_speed_mps_ = 0.0;
  SteeringReferences references_{};
  double tractor_progress_m_ = 0.0;
};

}  // namespace hitch::control_stack
