#pragma once
// The CAN sensor input as a runtime component: every pending frame received and checked
// (components/vehicle_io CanSensorLink: CRC, alive counter, timeouts) each tick, published as
//   sensors     the four measured signals: each value once per accepted frame (NaN when its
//               node reports the reading invalid), the newest valid values, the raw newest;
//   can_status  what the supervisor watches: the feedback messages' ages and failures, bus-off,
//               and each actuator ECU's own report (ActuatorState, NodeState).
// The bus is a device the composition hands over (CanDevices); no allocation after configure.
#include <array>
#include <cstdint>

#include "contracts/dbc/can_database.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "framework/can/can_transport.hpp"
#include "framework/runtime/component.hpp"

namespace hitch::can_sensor_input {

// The bus and its database; both outlive the components.
struct CanDevices {
  const can_bus::CanDatabase* database = nullptr;
  can::CanTransport* transport = nullptr;
};

class CanSensorInput final : public rt::Component {
 public:
  explicit CanSensorInput(const CanDevices& devices) : devices_(devices) {}
  rt::OutputPort<vehicle_ports::SensorSample> sensors{*this, "sensors"};
  rt::OutputPort<vehicle_ports::CanStatusSample> can_status{*this, "can_status"};

  const vehicle_io::CanSensorLink& link() const noexcept { return link_; }

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  double latest(std::uint32_t id, int signal) const noexcept;
  void fill_status(std::int64_t now_ns) noexcept;

  const CanDevices& devices_;
  vehicle_io::CanSensorLink link_;
  std::array<std::uint32_t, vehicle_ports::kSignals> feedback_ids_{};
  std::array<std::uint32_t, supervisor::kActuators> heartbeat_ids_{};
  std::array<int, supervisor::kActuators> node_state_signal_{};
  std::array<int, 2> actuator_state_signal_{};
  std::array<std::uint64_t, vehicle_ports::kSignals> accepted_seen_{};
  vehicle_ports::SensorSample sample_{};
  vehicle_ports::CanStatusSample status_{};
};

}  // namespace hitch::can_sensor_input
