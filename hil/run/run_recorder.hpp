#pragma once
// What the run loop records besides the trace: solver times (wall clock, statistics only) and
// simulated deadline misses, the vehicle side's rejections (for the faults that are only
// reported when noticed), the newest safe stop judged on the plant's truth, and the
// supervisor's events with the mode transitions they carry.
#include <array>
#include <cstdint>
#include <vector>

#include <span>

#include "hil/run/fault_judge.hpp"
#include "hil/run/run_summary.hpp"
#include "hil/run/vehicle_under_test.hpp"
#include "contracts/supervisor/supervisor_output.hpp"

namespace hitch::hil {

class RunRecorder {
 public:
  RunRecorder(RunRecord& record, std::size_t expected_samples);

  // An estimator step: its wall time when it ran (updated), a deadline miss when discarded.
  void estimator_solve(double solve_us, bool updated, bool missed_deadline);
  // This tick's solves of the controllers (none outside a control sample's results).
  void solves(std::span<const SolveReport> solves);
  // The vehicle's rejections, which the judge counts as noticing a fault.
  void vehicle_notices(const VehicleObservation& vehicle, double t_s, FaultJudge& judge);
  void observe_stop(const supervisor::SupervisorOutput& out, double t_s, double ground_speed_mps, double odometer_m);
  void finish_stop(double run_end_s);

 private:
  SolverTimes& solver(const char* component);

  RunRecord& record_;
  std::size_t expected_samples_;
  std::array<std::uint64_t, 4> rejected_before_{};
  double last_request_s_ = -1.0;
  std::uint64_t prior_resets_before_ = 0;
};

// Drains the supervisor's events after each step; mode changes become summary.json's `modes`.
class SupervisorLog {
 public:
  SupervisorLog() { events_.reserve(4096); }
  void drain(std::span<const supervisor::SupervisorEvent> events, RunRecord& record);
  const std::vector<supervisor::SupervisorEvent>& events() const noexcept { return events_; }

 private:
  std::vector<supervisor::SupervisorEvent> events_;
};

}  // namespace hitch::hil
