#pragma once
// Judges each injected fault as docs/hil-interface.md ("Unsafe", item 4) writes it: when it
// was detected, by which monitor, what the supervisor did, and whether detection came within
// the kind's budget. It watches the plant's truth for the two budgets that start when the
// fault begins to matter (a stuck sensor's true signal moving away from the stuck value, a
// stuck actuator's command moving away from its position; for a sensor the departure is the
// true signal's from its value when the sensor froze, as the frozen reading carries noise); nothing of it reaches the vehicle side.
//
// Detection: the first supervisor fault event at or after the fault's start whose HIL kind is
// the fault's kind (and whose antenna is the fault's, for GPS faults), up to 1 s after the fault
// ended; for the kinds the spec only asks to report (gps_degraded, can_corrupt, sensor_noise)
// also a measurement the vehicle side rejected during the fault. Response: the first mode the
// supervisor entered within 1 s of detection, else the mode then in force.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hil/plant/paper_plant.hpp"
#include "hil/run/fault_injector.hpp"
#include "hil/run/mode_change.hpp"
#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::hil {

// The injected fault kind a supervisor fault (by its name, as the graph's events carry it)
// detects; empty for the supervisor's own faults that no injection stands for (tracking,
// jackknife, solver status, ...). sensor_noise has none: it shows only through the estimate.
std::optional<FaultKind> injected_kind_of(std::string_view supervisor_fault) noexcept;
// The injected kind an event answers: its fault's, and component_crash for a component's
// restart and for a restart the supervisor refused (they answer a component that stopped).
std::optional<FaultKind> injected_kind_of(const supervisor::SupervisorEvent& event) noexcept;

// The timing a fault's budget depends on (the lockstep's rates and deadline budgets).
struct JudgeTiming {
  double control_period_s = 0.2;
  double estimator_period_s = 0.05;
  double lowlevel_period_s = 0.01;
  double solver_deadline_ms = 100.0;     // a solve over this is discarded (hil_run.cpp)
  double estimator_deadline_ms = 25.0;
};

// Something the vehicle side rejected (a measurement screen, the estimator's jump gate).
struct VehicleNotice {
  double t_s = 0.0;
  const char* by = "";      // "sensor_window", "estimator"
  const char* what = "";    // "speed", "hitch_angle", "tractor_steering", "trailer_steering", "gps"
};

struct FaultOutcome {
  const FaultSpec* fault = nullptr;
  bool injected = false;       // it started before the run ended
  double at_s = 0.0;
  double detected_at_s = std::numeric_limits<double>::quiet_NaN();
  std::string detected_by;     // monitor name; empty when nothing noticed
  std::string response;        // a mode name; empty when nothing noticed
  bool detection_required = false;
  double budget_from_s = std::numeric_limits<double>::quiet_NaN();  // when the budget started
  double budget_s = 0.0;
  bool missed = false;         // required and not detected within the budget
  std::string why_not_required;  // when detection was not required
};

class FaultJudge {
 public:
  FaultJudge(const std::vector<FaultSpec>& faults, const JudgeTiming& timing);

  // Every tick, after the injector has applied this tick's faults.
  // missed_deadline: indexed by GraphComponent, whether its result this tick came too late.
  void observe_tick(double t_s, const FaultInjector& injector, const PlantState& truth,
                    const ActuatorCommand& sent, const std::array<bool, kGraphComponents>& missed_deadline);
  void notice(const VehicleNotice& notice) { notices_.push_back(notice); }
  // A fault injected while the run goes on, at the injector's next index.
  void add(const FaultSpec& fault) {
    faults_.push_back(fault);
    watch_.emplace_back();
  }
  // What the sensor of sensor_stuck fault `fault_index` keeps reporting, each tick before
  // observe_tick (NaN while not stuck). The spec's budget starts when the true signal moves 2 deg
  // (0.1 m/s) away from this stuck value; without it (no sensor device), from the truth at onset.
  void stuck_reading(std::size_t fault_index, double reading) noexcept;

  std::vector<FaultOutcome> judge(const FaultInjector& injector, const std::vector<supervisor::SupervisorEvent>& events,
                                  const std::vector<ModeChange>& modes, double run_end_s) const;

 private:
  struct Watch {
    double moved_at_s = std::numeric_limits<double>::quiet_NaN();  // stuck kinds
    double truth_at_onset = std::numeric_limits<double>::quiet_NaN();  // sensor_stuck
    double stuck_reading = std::numeric_limits<double>::quiet_NaN();   // sensor_stuck
    int deadline_misses = 0;                                        // solver_overrun
    double first_slowed_release_s = std::numeric_limits<double>::quiet_NaN();  // solver_overrun
  };
  double budget_s(const FaultSpec& f) const noexcept;
  double deadline_s(GraphComponent component) const noexcept;
  double degraded_sigma_m(const FaultSpec& jump) const noexcept;

  std::vector<FaultSpec> faults_;
  JudgeTiming timing_;
  std::vector<Watch> watch_;
  std::vector<VehicleNotice> notices_;
};

}  // namespace hitch::hil
