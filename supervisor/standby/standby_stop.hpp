#pragma once
// The standby supervisor's own stop controller: when the controller process is gone it
// drives the actuators to a standstill itself, over its own CAN access. Minimal on purpose:
// speed valve closed (the hydrostatic drive stops the vehicle), both steering angles held
// at the last commanded values (a held angle keeps the rig on its current arc rather than
// swerving), every message at its DBC cycle time with its alive counter and E2E checksum.
// It sends on its own CAN ids (StandbyTractorSteerCmd, StandbyTrailerSteerCmd,
// StandbySpeedValveCmd): below the controller's, so they win arbitration, and the actuators
// follow them while they are fresh, so a controller still on the bus cannot undo the stop and
// the two streams are never mistaken for one (their alive counters are their own). Its
// heartbeat (HeartbeatStandby) goes out from the start, stopping or not. It reads one message,
// WheelEncoders' VehicleSpeed, to log when its stop reached standstill: the ids of
// receive_ids(), the SocketCAN filter of its socket.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contracts/dbc/can_database.hpp"
#include "components/can_bus/can_receiver.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::operator_io {

// The standby supervisor's node in schemas/hitch.dbc.
inline constexpr const char* kStandbyNode = "HITCH_STANDBY";

struct StopCommand {
  double tractor_steer_rad = 0;  // held
  double trailer_steer_rad = 0;  // held
};

struct StopFramesSent {
  std::uint64_t frames = 0;
  std::uint64_t refused = 0;     // the transport did not take the frame (bus-off, full)
  std::uint64_t heartbeats = 0;  // HeartbeatStandby frames sent
};

// The ids of the messages with a signal the node receives (the DBC's receivers), sorted: what
// its socket's CAN_RAW_FILTER lets through.
std::vector<std::uint32_t> receive_ids(const can_bus::CanDatabase& database, const std::string& node);

class StandbyStop {
 public:
  // The database must define StandbyTractorSteerCmd, StandbyTrailerSteerCmd,
  // StandbySpeedValveCmd, HeartbeatStandby and WheelEncoders; false and a reason otherwise.
  bool init(const can_bus::CanDatabase& database, std::string& error);
  // Sends every stop message whose cycle time is due at now_ns. No allocation.
  void step(std::int64_t now_ns, const StopCommand& hold, can::CanTransport& transport) noexcept;
  // Sends the heartbeat when due (NodeState operational). No allocation.
  void heartbeat(std::int64_t now_ns, can::CanTransport& transport) noexcept;
  // A received frame: WheelEncoders is checked (CRC, counter) and its VehicleSpeed kept.
  void observe(const can_frame& frame, std::int64_t now_ns) noexcept;
  // The newest valid vehicle speed, if one is fresher than the message's timeout.
  std::optional<double> vehicle_speed_mps(std::int64_t now_ns) const noexcept;
  const StopFramesSent& sent() const noexcept { return sent_; }

 private:
  struct Output {
    const can_bus::MessageDef* message = nullptr;
    std::int64_t period_ns = 0;
    std::int64_t next_ns = 0;
    std::uint8_t counter = 0;
  };
  bool send(Output& output, double value, std::int64_t now_ns, can::CanTransport& transport) noexcept;

  Output tractor_{};
  Output trailer_{};
  Output valve_{};
  Output heartbeat_{};
  can_bus::MessageReceiver encoders_;
  std::uint32_t encoders_id_ = 0;
  int vehicle_speed_signal_ = -1;
  StopFramesSent sent_{};
};

}  // namespace hitch::operator_io
