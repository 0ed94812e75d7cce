#pragma once
// The estimator (NMHE, paper eq. 11) as a runtime component, meant to run as a worker at the
// receivers' 20 Hz with a deadline budget: its inputs are the samples latched at its release.
//   tractor_fix, trailer_fix  the receivers' newest fixes (a fix is offered once, when its
//                             `fixes` count has moved);
//   lowlevel                  the screened low-level samples: their mean since the previous
//                             step is the frame's steering, hitch angle and speed;
//   sensors                   the newest valid measurements, for the start;
//   supervision               the supervisor's status (delayed; optional): while it takes a
//                             stuck hitch-angle or speed reading from the estimate, the
//                             estimator does too. The hitch angle then comes from the
//                             estimate's own two yaws (the low-level loops have dropped the
//                             reading), the speed from the supervisor's GPS-anchored
//                             estimated_speed_mps; the measured signal returns when the flag
//                             clears.
// It starts on the first fix of both antennas with a valid hitch angle (yaw from the path
// heading at the tractor's closest point: the vehicle starts aligned with the path), then
// updates once per release; `estimate` carries each result and which antenna's fix, if any,
// was gated out as a jump. Everything is sized at construction; step never allocates.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>

#include "components/nmhe/moving_horizon_estimator.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/component.hpp"

namespace hitch::estimator {

class EstimatorComponent final : public rt::Component {
 public:
  explicit EstimatorComponent(const vehicle_ports::VehicleSetup& setup);
  rt::InputPort<vehicle_ports::GpsFixSample> tractor_fix{*this, "tractor_fix"};
  rt::InputPort<vehicle_ports::GpsFixSample> trailer_fix{*this, "trailer_fix"};
  rt::InputPort<vehicle_ports::LowlevelSample> lowlevel{*this, "lowlevel"};
  rt::InputPort<vehicle_ports::SensorSample> sensors{*this, "sensors"};
  rt::InputPort<supervisor::SupervisorOutput> supervision{*this, "supervision"};
  rt::OutputPort<vehicle_ports::EstimateSample> estimate{*this, "estimate"};

  const nmhe::MovingHorizonEstimator& estimator() const noexcept { return *estimator_; }  // once configured

 protected:
  // Builds the estimator from the setup; refuses, with its reason, settings it rejects.
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  bool drawbar() const noexcept;
  std::optional<double> trailer_input(std::optional<double> delta_i_rad) const noexcept;
  void try_start(std::int64_t now_ns) noexcept;
  void update(std::int64_t now_ns) noexcept;
  void drain_window(nmhe::MeasurementFrame& frame) noexcept;
  void take_flagged_signals(nmhe::MeasurementFrame& frame) const noexcept;
  double estimated_hitch_angle_rad(const nmhe::MeasurementFrame& frame) const noexcept;
  void publish(bool jump_tractor, bool jump_trailer) noexcept;

  const vehicle_ports::VehicleSetup& setup_;
  std::unique_ptr<nmhe::MovingHorizonEstimator> estimator_;
  bool started_ = false;
  std::array<std::uint64_t, 2> fixes_seen_{};
  std::uint64_t window_cursor_ = 0;  // screened samples already averaged
  std::int64_t last_ns_ = 0;
  double time_s_ = 0.0;
  vehicle_ports::EstimateSample sample_{};
  std::chrono::steady_clock::time_point step_start_{};  // of the step in progress
};

}  // namespace hitch::estimator
