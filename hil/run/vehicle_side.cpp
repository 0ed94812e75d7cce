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
  if (!supervisor::load_supervisor_config_node(node, scenario.file, config, error)) return false;
  // The loader starts from the library's defaults; what the scenario leaves out stays the HIL's.
  if (!node["nominal_mode"]) config.nominal_mode = hil.nominal_mode;
  if (!node["nominal_speed_limit_mps"]) config.nominal_speed_limit_mps = hil.nominal_speed_limit_mps;
  if (!node["tracking"]) config.tracking = hil.tracking;
  if (!node["health"]) config.health = hil.health;
  if (!node["can"]) config.can = hil.can;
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
