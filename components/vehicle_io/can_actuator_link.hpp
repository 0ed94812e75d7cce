#pragma once
// The vehicle's CAN actuator outputs: the steering references of both PI steering loops and the
// hydrostat's valve opening, each in its DBC command frame with alive counter and CRC, sent on
// the DBC cycle (20 ms), plus the controller's heartbeat (100 ms). A reference outside the
// DBC range (+-35 deg tractor, +-25 deg trailer, +-100 %) is clamped and counted; a non-finite
// one is not sent (counted), so the actuator node holds and brakes after its 200 ms timeout,
// which is what it must do when the controller has nothing sane to say.
#include <cstdint>
#include <string>

#include "components/vehicle_io/cyclic_frame_sender.hpp"

namespace hitch::vehicle_io {

struct ActuatorCommands {
  double tractor_steer_rad = 0.0;
  double trailer_steer_rad = 0.0;
  double valve_percent = 0.0;
  bool enable = true;  // Enable = 0 tells the nodes to hold (and the speed valve to brake)
};

enum class ControllerNodeState : std::uint8_t { kBooting = 0, kOperational = 1, kDegraded = 2, kFault = 3 };

class CanActuatorLink {
 public:
  // database must outlive the link. Empty on success, else why.
  std::string configure(const can_bus::CanDatabase& database, can::CanTransport& transport,
                        std::int64_t first_due_ns = CyclicFrameSender::kAtFirstTick);

  // Sends the commands whose cycle is due at now_ns (call at least every 10 ms).
  void step(std::int64_t now_ns, const ActuatorCommands& commands, ControllerNodeState state) noexcept;

  const CyclicFrameSender& tractor() const noexcept { return tractor_; }
  const CyclicFrameSender& trailer() const noexcept { return trailer_; }
  const CyclicFrameSender& valve() const noexcept { return valve_; }
  const CyclicFrameSender& heartbeat() const noexcept { return heartbeat_; }
  // Sends the transport refused in a row, over all four messages; 0 after one goes out.
  std::uint32_t refused_send_streak() const noexcept { return refused_streak_; }

 private:
  can::CanTransport* transport_ = nullptr;
  CyclicFrameSender tractor_, trailer_, valve_, heartbeat_;
  int tractor_angle_ = -1, tractor_enable_ = -1;
  int trailer_angle_ = -1, trailer_enable_ = -1;
  int valve_opening_ = -1, valve_enable_ = -1;
  int node_state_ = -1;
  std::uint32_t refused_streak_ = 0;

  void send_due(CyclicFrameSender& sender, std::int64_t now_ns) noexcept;
};

}  // namespace hitch::vehicle_io
