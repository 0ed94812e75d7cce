#include "hil/run/vehicle_side.hpp"

#include <chrono>

#include "supervisor/supervisor_config_loader.hpp"

namespace hitch::hil {
namespace {

// Measures solve times for the statistics; nothing the run computes depends on it.
class WallClock final : public ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};
const WallClock kWallClock;

control_stack::ControllerSetKind stack_kind(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kCentralized: return control_stack::ControllerSetKind::kCentralized;
    case ControllerKind::kDecentralized: return control_stack::ControllerSetKind::kDecentralized;
    case ControllerKind::kCooperative: break;
  }
  return control_stack::ControllerSetKind::kCooperative;
}

supervisor::Mode nominal_mode(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kCentralized: return supervisor::Mode::kCentralized;
    case ControllerKind::kDecentralized: return supervisor::Mode::kDecentralized;
    case ControllerKind::kCooperative: break;
  }
  return supervisor::Mode::kCooperative;
}

}  // namespace

bool supervisor_config_for(const Scenario& scenario, supervisor::SupervisorConfig& config, std::string& error) {
  const auto hil = vehicle::default_supervisor_config(nominal_mode(scenario.controller), scenario.speed_mps,
                                                      scenario.corridor_m);
  config = hil;
  const YAML::Node node = scenario.supervisor_config;
  if (!node.IsDefined() || node.IsNull()) return true;
  // The loader starts from the library's defaults (and its validator may fill the node's
  // defaults in): what the scenario itself leaves out stays the HIL's.
  const bool has_mode = node["nominal_mode"].IsDefined();
  const bool has_speed = node["nominal_speed_limit_mps"].IsDefined();
  const bool has_tracking = node["tracking"].IsDefined();
  const bool has_health = node["health"].IsDefined();
  const bool has_can = node["can"].IsDefined();
  if (!supervisor::load_supervisor_config_node(YAML::Clone(node), scenario.file, config, error)) return false;
  if (!has_mode) config.nominal_mode = hil.nominal_mode;
  if (!has_speed) config.nominal_speed_limit_mps = hil.nominal_speed_limit_mps;
  if (!has_tracking) config.tracking = hil.tracking;
  if (!has_health) config.health = hil.health;
  if (!has_can) config.can = hil.can;
  if (const std::string invalid = config.validate(); !invalid.empty()) {
    error = scenario.file + ": supervisor.config: " + invalid;
    return false;
  }
  return true;
}

bool vehicle_loop_config_for(const Scenario& scenario, const RichPlantConfig& plant, const pxi::PxiHil& hil,
                             const pxi::PxiHilConfig& pxi, vehicle::VehicleLoopConfig& c, std::string& error) {
  if (!supervisor_config_for(scenario, c.supervisor, error)) return false;
  c.stack.controller = stack_kind(scenario.controller);
  c.stack.reference_mode = scenario.reference;
  c.stack.planned_speed_mps = scenario.speed_mps;
  c.stack.lowlevel_sample_s = 0.01;
  c.planned_speed_mps = scenario.speed_mps;
  c.speed_at_full_valve_mps = plant.drive.speed_at_full_valve_mps;
  c.solver_deadline_ms = kSolverDeadlineMs;
  c.estimator_deadline_ms = kEstimatorDeadlineMs;
  c.gps.tractor.device_path = hil.serial_path(pxi::GpsAntenna::kTractor);
  c.gps.trailer.device_path = hil.serial_path(pxi::GpsAntenna::kTrailer);
  c.gps.datum = pxi.tractor_gps.datum;
  c.timing_clock = &kWallClock;
  return true;
}

}  // namespace hitch::hil
