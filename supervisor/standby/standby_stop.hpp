#pragma once
// The standby supervisor's own stop controller: when the controller process is gone it
// drives the actuators to a standstill itself, over its own CAN access. Minimal on purpose:
// speed valve closed (the hydrostatic drive stops the vehicle), both steering angles held
// at the last commanded values (a held angle keeps the rig on its current arc rather than
// swerving), every message at its DBC cycle time with its alive counter and E2E checksum.
#include <cstdint>

#include "components/can_bus/can_database.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::operator_io {

struct StopCommand {
  double tractor_steer_rad = 0;  // held
  double trailer_steer_rad = 0;  // held
};

struct StopFramesSent {
  std::uint64_t frames = 0;
  std::uint64_t refused = 0;  // the transport did not take the frame (bus-off, full)
};

class StandbyStop {
 public:
  // The database must define TractorSteerCmd, TrailerSteerCmd and SpeedValveCmd; false and
  // a reason otherwise.
  bool init(const can_bus::CanDatabase& database, std::string& error);
  // Sends every message whose cycle time is due at now_ns. No allocation.
  void step(std::int64_t now_ns, const StopCommand& hold, can::CanTransport& transport) noexcept;
  const StopFramesSent& sent() const noexcept { return sent_; }

 private:
  struct Output {
    const can_bus::MessageDef* message = nullptr;
    std::int64_t period_ns = 0;
    std::int64_t next_ns = 0;
    std::uint8_t counter = 0;
  };
  void send(Output& output, double value, std::int64_t now_ns, can::CanTransport& transport) noexcept;

  Output tractor_{};
  Output trailer_{};
  Output valve_{};
  StopFramesSent sent_{};
};

}  // namespace hitch::operator_io
