#pragma once
// The HIL's actuator ECUs on the CAN bus: TRACTOR_STEER, TRAILER_STEER and
// SPEED_VALVE each receive their command (TractorSteerCmd, TrailerSteerCmd, SpeedValveCmd),
// check it as an ECU does (DLC, CRC, alive counter, range: the HIL's own EcuCommandCheck), and pass
// the reference on to the plant's hardware. When no valid command with Enable = 1 has arrived
// for the DBC's timeout (200 ms), or none ever did, a steering node holds the angle it has and
// the speed-valve node closes the valve and brakes. Each also receives the standby
// supervisor's stop on its own id (StandbyTractorSteerCmd, ...), checked the same way: while a
// valid one with Enable = 1 is fresher than its timeout the node follows it, whatever the
// controller sends, so a controller still on the bus cannot undo the stop. Each sends its
// heartbeat (100 ms). Fault hook: a stuck steering actuator (the plant's cylinder stops
// moving; the node reports fault).
#include <array>
#include <cstdint>
#include <string>

#include "contracts/dbc/can_database.hpp"
#include "hil/pxi/ecu_command_check.hpp"
#include "hil/pxi/node_frame_sender.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"

namespace hitch::hil::pxi {

enum class ActuatorNode : std::uint8_t { kTractorSteer = 0, kTrailerSteer = 1, kSpeedValve = 2 };

// The DBC's ActuatorState values (TractorSteerFb, TrailerSteerFb).
enum class ActuatorState : std::uint8_t { kOff = 0, kReady = 1, kActive = 2, kHolding = 3, kFault = 4 };

struct ActuatorNodeTransports {
  can::CanTransport* tractor_steer = nullptr;
  can::CanTransport* trailer_steer = nullptr;
  can::CanTransport* speed_valve = nullptr;
};

struct ActuatorNodeCounts {
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;  // failed the ECU's checks
  std::uint64_t holds = 0;              // transitions into holding (timeout or Enable = 0)
  std::uint64_t standby_accepted = 0;   // the standby supervisor's stop frames that passed the checks
  std::uint64_t standby_rejected = 0;
  std::uint64_t standby_ticks = 0;      // ticks the node followed the standby's stop
  std::int64_t hold_since_ns = -1;      // when the current hold began; -1 while active
};

class CanActuatorNodes {
 public:
  // database and transports must outlive the nodes. Empty on success, else why.
  std::string configure(const can_bus::CanDatabase& database, const ActuatorNodeTransports& transports);

  // Receives every pending frame, decides each node's state at now_ns, applies the stuck
  // faults to the plant and returns what the hardware is told until the next tick.
  PlantInputs tick(std::int64_t now_ns, TractorTrailerPlant& plant) noexcept;

  void set_stuck(ActuatorNode node, bool stuck) noexcept { nodes_[index(node)].stuck = stuck; }

  ActuatorState state(ActuatorNode node) const noexcept { return nodes_[index(node)].state; }
  // True while the node follows the standby supervisor's stop rather than the controller.
  bool following_standby(ActuatorNode node) const noexcept { return nodes_[index(node)].following_standby; }
  const ActuatorNodeCounts& counts(ActuatorNode node) const noexcept { return nodes_[index(node)].counts; }

 private:
  struct Node {
    can::CanTransport* transport = nullptr;
    std::uint32_t command_id = 0;
    EcuCommandCheck receiver;
    int value_signal = -1;
    int enable_signal = -1;
    std::uint32_t standby_id = 0;
    EcuCommandCheck standby;  // the same signals as the command (the DBC says so)
    bool following_standby = false;
    NodeFrameSender heartbeat;
    int node_state_signal = -1;
    ActuatorState state = ActuatorState::kReady;
    double held_value = 0.0;
    bool stuck = false;
    ActuatorNodeCounts counts{};
  };

  static std::size_t index(ActuatorNode node) noexcept { return static_cast<std::size_t>(node); }
  void receive(Node& node, std::int64_t now_ns) noexcept;
  // The node's reference: the command while active, else the value held.
  double decide(Node& node, std::int64_t now_ns, double actual) noexcept;

  std::array<Node, 3> nodes_{};
};

}  // namespace hitch::hil::pxi
