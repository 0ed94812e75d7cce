#pragma once
// The vehicle as the HIL sees it: something that takes one base tick at a time on the HIL's
// clock and talks to the emulated PXI devices (serial lines, CAN) on its own. What the HIL
// records and judges it reads from the vehicle's published outputs and the runtime's reports
// (VehicleObservation), never from the vehicle's components. In lockstep the HIL also drives
// the vehicle's simulated execution time and stops its components (the scenario's
// solver_overrun and component_crash).
//
// The composition layer builds the vehicle (app/hil_run): hil/ names no vehicle
// component. A run gets it through RunOptions::make_vehicle or, by default, the factory the
// program installed with set_default_vehicle_factory.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "contracts/dbc/can_database.hpp"
#include "contracts/solve_status.hpp"
#include "contracts/path/path.hpp"
#include "hil/plant/rich_plant_config.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "hil/scenario/scenario.hpp"
#include "contracts/supervisor/measured_signals.hpp"
#include "contracts/supervisor/supervisor_output.hpp"
#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::hil {

// A control sample's solve of one solver component (its wall time is statistics only).
struct SolveReport {
  const char* component = "";  // "tractor", "trailer", "centralized"
  bool solved = false;         // a result came in (solve_us is its time)
  double solve_us = 0.0;
  bool missed_deadline = false;
};

struct VehicleObservation {
  bool started = false;                    // the estimator has started
  std::array<double, 6> est_pose{};        // x_t, y_t, theta, x_i, y_i, psi
  double est_mu = 1.0, est_kappa = 1.0, est_eta = 1.0;
  double est_mu_std = 0.0, est_kappa_std = 0.0, est_eta_std = 0.0;  // the estimator's own deviations
  std::uint64_t est_prior_resets = 0;      // arrival-cost resets of the estimator so far
  double est_tractor_drms_m = 0.0;        // the estimator's own position uncertainty per antenna
  double est_trailer_drms_m = 0.0;
  supervisor::MeasuredSignals measured{};  // the newest raw measurements (NaN: invalid)
  double ref_delta_t_rad = 0.0;            // the steering references in force
  double ref_delta_i_rad = 0.0;
  contracts::SolveStatus ref_status = contracts::SolveStatus::kNonFiniteInput;
  double sent_delta_t_rad = 0.0;           // what the actuator output sent this tick
  double sent_delta_i_rad = 0.0;
  supervisor::SupervisorOutput output{};
  // This tick only:
  bool estimator_updated = false;
  bool estimator_missed_deadline = false;
  double estimator_solve_us = 0.0;
  bool estimator_rejected_gps = false;     // its newest update gated a fix out as a jump
  std::array<bool, kGraphComponents> missed_deadline{};  // by GraphComponent
  std::array<SolveReport, 4> solves{};
  int solve_count = 0;
  std::array<std::uint64_t, 4> sensor_rejections{};  // screened out so far, per measured signal
  std::span<const supervisor::SupervisorEvent> events;
  // The graph's own account of its ticks: when this one began on the vehicle's clock (real
  // time: CLOCK_MONOTONIC) and how long it took, and the steps the supervisor and the actuator
  // output have completed so far (both step every tick, whatever a solve is doing).
  std::int64_t tick_start_ns = 0;
  std::int64_t tick_duration_ns = 0;
  std::uint64_t supervisor_steps = 0;
  std::uint64_t actuator_steps = 0;
};

class VehicleUnderTest {
 public:
  virtual ~VehicleUnderTest() = default;
  // One base tick at now_ns (lockstep: the vehicle's simulated clock is set to it).
  virtual void step(std::int64_t now_ns) noexcept = 0;
  virtual const VehicleObservation& observation() const noexcept = 0;
  // Lockstep faults of this tick: the simulated extra execution time of a component's next
  // release [ms] (0: none) and whether it is stopped.
  virtual void set_faults(const std::array<double, kGraphComponents>& extra_ms,
                          const std::array<bool, kGraphComponents>& crashed) noexcept = 0;
  virtual std::int64_t base_period_ns() const noexcept = 0;
  virtual int control_every_ticks() const noexcept = 0;  // the control rate group's divisor
  virtual double solver_deadline_ms() const noexcept = 0;
  virtual double estimator_deadline_ms() const noexcept = 0;
};

struct VehicleContext {
  const Scenario* scenario = nullptr;
  const reference::Path* path = nullptr;
  const can_bus::CanDatabase* database = nullptr;
  const RichPlantConfig* plant = nullptr;
  pxi::PxiHil* hil = nullptr;
  const pxi::PxiHilConfig* pxi = nullptr;
  bool realtime = false;
  std::string deployment;  // empty: the composition's default for lockstep or real time
  std::string record_path;  // non-empty: the vehicle graph records every component input there
};

using VehicleFactory = std::function<std::unique_ptr<VehicleUnderTest>(const VehicleContext&, std::string& error)>;

void set_default_vehicle_factory(VehicleFactory factory);
const VehicleFactory& default_vehicle_factory();

}  // namespace hitch::hil
