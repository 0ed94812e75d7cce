#pragma once
// The HIL side of the vehicle's I/O in one object: two serial RTK
// receivers on pseudo-terminals (with their .nmea logs), the CAN sensor and actuator nodes on a
// bus (with can.log), driven from the rich plant. Two transports:
//  - lockstep: an InProcessCanBus whose time is the simulated time; every frame sent in a tick
//    is delivered in that tick; the GPS lines are pseudo-terminals read back by the vehicle
//    side's receivers up to the line count written (gps_lines_written; deterministic bytes);
//  - real time: a CanBroker on a Unix socket with one UserspaceCanClient per node (the same
//    broker a separate hitch process connects to), the same pseudo-terminals, the wall clock.
// The per-tick call sequence is in docs/pxi.md. No allocation per tick after create().
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "contracts/dbc/can_database.hpp"
#include "framework/can/inprocess_can_bus.hpp"
#include "framework/can/userspace_can_bus.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "hil/pxi/can_actuator_nodes.hpp"
#include "hil/pxi/can_bus_log.hpp"
#include "hil/pxi/can_sensor_nodes.hpp"
#include "hil/pxi/gps_receiver_emulator.hpp"
#include "hil/pxi/pseudo_terminal.hpp"

namespace hitch::hil::pxi {

enum class PxiTransport : std::uint8_t { kLockstep, kRealTime };
enum class GpsAntenna : std::uint8_t { kTractor = 0, kTrailer = 1 };

struct PxiHilConfig {
  PxiTransport transport = PxiTransport::kLockstep;
  std::string out_dir;             // gps_tractor.nmea, gps_trailer.nmea, can.log; empty: no logs
  std::string broker_socket_path;  // real time only
  GpsReceiverConfig tractor_gps{};
  GpsReceiverConfig trailer_gps{};
  SensorNodesConfig sensors{};
  // The UTC second simulated time 0 stands for: can.log's timestamps and both receivers' date
  // and time (it overrides their own unix_time_at_zero_s).
  std::uint64_t unix_time_at_zero_s = kDefaultStartUtcUnixS;
  std::uint64_t seed = 1;
};

// The rich plant's antenna and sensor parameters (sigma, latency, rate, angle noise and
// resolution) and seed carried into the devices; each device gets its own seed from it.
PxiHilConfig pxi_config_from(const RichPlantConfig& plant, PxiTransport transport, const std::string& out_dir);

class PxiHil {
 public:
  // database must outlive the object. Null with error set on failure.
  static std::unique_ptr<PxiHil> create(const can_bus::CanDatabase& database, const PxiHilConfig& config,
                                        std::string& error);
  ~PxiHil();
  PxiHil(const PxiHil&) = delete;
  PxiHil& operator=(const PxiHil&) = delete;

  // Start of a tick, the plant at now_ns: sets the bus time (or services the broker), lets the
  // receivers measure and write, and the sensor nodes send what is due.
  void sense(std::int64_t now_ns, const TractorTrailerPlant& plant) noexcept;
  // After the vehicle side sent its commands: the actuator nodes receive them and decide; the
  // logs take the tick's frames. Returns the plant's inputs for the coming tick.
  PlantInputs actuate(std::int64_t now_ns, TractorTrailerPlant& plant) noexcept;

  // What the vehicle side connects to.
  can::CanTransport& vehicle_transport() noexcept { return *vehicle_transport_; }
  const std::string& serial_path(GpsAntenna antenna) const noexcept { return ptys_[index(antenna)].slave_path(); }
  std::uint64_t gps_lines_written(GpsAntenna antenna) const noexcept {
    return receivers_[index(antenna)]->counts().sentences_written;
  }

  GpsReceiverEmulator& gps(GpsAntenna antenna) noexcept { return *receivers_[index(antenna)]; }
  CanSensorNodes& sensor_nodes() noexcept { return sensors_; }
  CanActuatorNodes& actuator_nodes() noexcept { return actuators_; }
  can::InProcessCanBus* lockstep_bus() noexcept { return bus_.get(); }
  can::CanBroker* broker() noexcept { return broker_.get(); }
  std::uint64_t can_frames_logged() const noexcept { return can_log_open_ ? can_log_.frames_logged() : 0; }

  // Flushes and closes the logs; false (with error) if any write failed.
  bool close(std::string& error);

 private:
  PxiHil() = default;
  static std::size_t index(GpsAntenna antenna) noexcept { return static_cast<std::size_t>(antenna); }
  void service(std::int64_t now_ns) noexcept;

  PxiTransport transport_ = PxiTransport::kLockstep;
  std::unique_ptr<can::InProcessCanBus> bus_;
  std::unique_ptr<can::CanBroker> broker_;
  std::array<std::unique_ptr<can::UserspaceCanClient>, 7> clients_;
  can::CanTransport* vehicle_transport_ = nullptr;
  std::array<PseudoTerminal, 2> ptys_;
  std::array<FileByteSink, 2> nmea_logs_;
  std::array<std::unique_ptr<GpsReceiverEmulator>, 2> receivers_;
  CanSensorNodes sensors_;
  CanActuatorNodes actuators_;
  CanBusLog can_log_;
  bool can_log_open_ = false;
};

}  // namespace hitch::hil::pxi
