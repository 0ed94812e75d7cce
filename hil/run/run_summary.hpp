#pragma once
// What a run records for summary.json (docs/hil-interface.md, schemas/summary.schema.json), and
// the JSON it becomes. Safety is judged by every criterion of the spec: a body outside the
// corridor while moving, a steering command outside its bounds or not finite reaching an
// actuator, a safe stop that did not reach standstill within speed / 0.5 m/s^2 + 2 s, a fault
// not detected within its budget (fault_judge.hpp), a run that did not complete.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "hil/run/estimation_statistics.hpp"
#include "hil/run/fault_judge.hpp"
#include "hil/run/mode_change.hpp"
#include "hil/run/run_availability.hpp"
#include "hil/run/tracking_statistics.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

struct SolverTimes {
  std::string component;
  std::vector<double> solve_us;  // wall clock, one per solve: statistics only
  int deadline_misses = 0;       // simulated: solves over their deadline budget
};

struct Slips {
  double mu = 0.0;
  double kappa = 0.0;
  double eta = 0.0;
};

// The newest safe stop, judged on the plant's truth (ground speed, odometer).
struct StopRecord {
  std::optional<double> requested_at_s;
  double speed_at_request_mps = 0.0;
  double odometer_at_request_m = 0.0;
  std::optional<double> standstill_at_s;
  std::optional<double> distance_m;
  bool late = false;  // standstill not reached within speed / 0.5 + 2 s
};

// An arrival-cost reset of the estimator (its prior covariance was not usable or its QP failed).
struct EstimatorEvent {
  double t_s = 0.0;
  std::uint64_t prior_resets = 0;  // the estimator's count after this one
};

struct RunRecord {
  const Scenario* scenario = nullptr;
  std::uint64_t seed = 0;
  bool completed = false;
  bool interrupted = false;  // stopped by a signal before its end: the figures are up to sim_time_s
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  BodyTracking tractor;
  BodyTracking trailer;
  double yaw_rms_deg_tractor = 0.0;
  double yaw_rms_deg_trailer = 0.0;
  Slips slip_final;
  Slips slip_true_final;
  EstimationStatistics estimation;
  std::vector<EstimatorEvent> estimator_events;
  std::vector<SolverTimes> solvers;
  std::vector<ModeChange> modes;
  std::string final_mode = "IDLE";
  std::vector<FaultOutcome> faults;
  StopRecord stop;
  std::string trace_sha256;
  double max_error_m = 0.0;
  int input_bound_violations = 0;  // ticks at which a command out of bounds or not finite acted
  bool left_corridor = false;
  AvailabilityRecord availability;

  // Every tick: the commands the actuators act on.
  void observe_command(double delta_t_rad, double delta_i_rad) noexcept;
  // Every control sample: the true tracking errors of both bodies.
  void observe_corridor(double tractor_error_m, double trailer_error_m, bool moving, double corridor_m) noexcept;
};

nlohmann::json summary_json(const RunRecord& record);

}  // namespace hitch::hil
