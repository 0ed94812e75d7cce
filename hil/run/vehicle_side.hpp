#pragma once
// The HIL's glue around the vehicle loop (components/vehicle): the loop's configuration for a
// scenario, and the hooks through which the lockstep run applies the runtime's faults
// (solver_overrun as simulated solve time, component_crash) from the fault timeline. Everything
// else the vehicle loop sees arrives through the PXI devices.
#include <string>

#include "components/vehicle/vehicle_loop.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "hil/run/fault_injector.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

inline constexpr double kSolverDeadlineMs = 100.0;
inline constexpr double kEstimatorDeadlineMs = 25.0;

static_assert(static_cast<int>(vehicle::LoopComponent::kLowlevel) == static_cast<int>(GraphComponent::kLowlevel) &&
              static_cast<int>(vehicle::LoopComponent::kTractor) == static_cast<int>(GraphComponent::kTractor) &&
              static_cast<int>(vehicle::LoopComponent::kCentralized) == static_cast<int>(GraphComponent::kCentralized) &&
              vehicle::kLoopComponents == kGraphComponents);

// The supervisor's configuration for a scenario: nominal mode from `controller`, the corridor,
// the health components and CAN messages of the vehicle loop, then `supervisor.config`.
bool supervisor_config_for(const Scenario& scenario, supervisor::SupervisorConfig& config, std::string& error);

// The vehicle loop for a scenario, its receivers on the HIL's serial lines.
bool vehicle_loop_config_for(const Scenario& scenario, const RichPlantConfig& plant, const pxi::PxiHil& hil,
                             const pxi::PxiHilConfig& pxi, vehicle::VehicleLoopConfig& config, std::string& error);

class FaultHooks final : public vehicle::LoopHooks {
 public:
  explicit FaultHooks(const FaultInjector& faults) : faults_(faults) {}
  double extra_solve_ms(vehicle::LoopComponent c) const noexcept override {
    return faults_.solve_extra_ms(static_cast<GraphComponent>(c));
  }
  bool crashed(vehicle::LoopComponent c) const noexcept override {
    return faults_.crashed(static_cast<GraphComponent>(c));
  }

 private:
  const FaultInjector& faults_;
};

}  // namespace hitch::hil
