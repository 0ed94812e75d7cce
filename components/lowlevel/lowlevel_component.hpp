#pragma once
// The low-level loops as a runtime component, stepped every tick (100 Hz) whatever a solve
// is doing: each measurement from `sensors` screened as the estimator screens it
// (control_stack SensorWindow: non-finite and out-of-range values rejected and counted), the
// accepted steering and a low-pass of the wheel speed kept for the controllers, the PI
// steering loops on the steering references of `command` and the speed cascade on its speed
// setpoint. `state` carries all of it, with the screened samples of the last 16 ticks, which
// the estimator averages over its own period (so the two never share a window object).
// `supervision` (the supervisor's status, delayed; optional) carries its response to a stuck
// hitch-angle or speed sensor it rides through: the reading is dropped and the signal taken
// from the estimate, for the loops and the estimator alike (the supervisor still judges the
// raw reading on `sensors`: detection and response are separate).
#include <memory>

#include "components/control_stack/sensor_window.hpp"
#include "components/lowlevel/speed_cascade.hpp"
#include "components/lowlevel/steering_loop.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/component.hpp"

namespace hitch::lowlevel {

class LowlevelComponent final : public rt::Component {
 public:
  explicit LowlevelComponent(const vehicle_ports::VehicleSetup& setup);
  rt::InputPort<vehicle_ports::SensorSample> sensors{*this, "sensors"};
  rt::InputPort<vehicle_ports::ActuatorCommandSample> command{*this, "command"};
  rt::InputPort<supervisor::SupervisorOutput> supervision{*this, "supervision"};
  rt::OutputPort<vehicle_ports::LowlevelSample> state{*this, "state"};

 protected:
  // Builds the loops from the setup; refuses, with their reason, a configuration they reject.
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  const vehicle_ports::VehicleSetup& setup_;
  control_stack::SensorWindow screen_;
  std::unique_ptr<SteeringLoop> tractor_loop_;
  std::unique_ptr<SteeringLoop> trailer_loop_;
  std::unique_ptr<SpeedCascade> speed_cascade_;
  vehicle_ports::LowlevelSample sample_{};
};

}  // namespace hitch::lowlevel
