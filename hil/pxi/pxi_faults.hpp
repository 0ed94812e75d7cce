#pragma once
// The scenario's I/O faults (hil::FaultSpec) on the PXI devices' hooks, tick by tick: each
// fault is active in [at_s, at_s + duration_s) and the hooks are set from every active fault
// at once, so overlapping faults combine and an ended fault leaves nothing behind.
//   gps_dropout -> the receiver falls silent; gps_degraded -> its quality and sigma (the
//   kind's typical sigma if none given); gps_jump -> its position offset to the left of the
//   body's heading at the fault's start; nan on a GPS signal -> a receiver without a fix
//   (NMEA cannot carry NaN); can_loss / can_corrupt -> drop / corrupt rules of the bus's
//   injector for the message (or every id); can_bus_off -> HITCH_CTRL's controller goes
//   bus-off at the start for the duration; sensor_stuck / sensor_noise / nan on a sensor ->
//   the sensor node's stuck / extra noise / invalid state; actuator_stuck -> the actuator node.
// solver_overrun and component_crash are not I/O faults: handles() says false, apply skips them.
#include <cstdint>
#include <string>
#include <vector>

#include "contracts/dbc/can_database.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "hil/scenario/fault_spec.hpp"

namespace hitch::hil::pxi {

class PxiFaults {
 public:
  // Empty on success, else the first fault this cannot map (a CAN message not in the DBC).
  std::string configure(const std::vector<FaultSpec>& faults, const can_bus::CanDatabase& database);

  // A fault injected while the run goes on (hitch hil inject); empty on success, as configure.
  std::string add(const FaultSpec& fault, const can_bus::CanDatabase& database);

  static bool handles(FaultKind kind) noexcept;

  // Call at the start of each tick, before PxiHil::sense().
  void apply(double t_s, std::int64_t now_ns, PxiHil& hil, const TractorTrailerPlant& plant) noexcept;

  // What a sensor_stuck fault's sensor keeps reporting (NaN while it is not stuck): the spec's
  // "stuck value", which the judge compares the true signal with.
  static double stuck_reading(PxiHil& hil, SensorSignal signal) noexcept;

  // How many faults have started so far (for the summary's fault list).
  std::size_t started() const noexcept { return started_; }

 private:
  struct Entry {
    FaultSpec spec;
    std::uint32_t can_id = 0;
    bool active = false;
    double offset_east_m = 0.0;
    double offset_north_m = 0.0;
  };

  std::vector<Entry> entries_;
  std::size_t started_ = 0;
};

}  // namespace hitch::hil::pxi
