#pragma once
// What a run records for summary.json (specs/hil-interface.md, schemas/summary.schema.json), and
// the JSON it becomes. Safety is judged here by the spec's rules that v1 can see: a body outside
// the corridor while moving, a steering command outside its bounds or not finite, a run that did
// not complete. Fault detection and safe stops belong to the supervisor issue; with no faults
// injected, `faults` is empty and the safe-stop fields are null.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "hil/run/tracking_statistics.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

struct ModeChange {
  double t_s = 0.0;
  std::string mode;
  std::string reason;
};

struct SolverTimes {
  std::string component;
  std::vector<double> solve_us;  // one per control sample
};

struct Slips {
  double mu = 0.0;
  double kappa = 0.0;
  double eta = 0.0;
};

struct RunRecord {
  const Scenario* scenario = nullptr;
  std::uint64_t seed = 0;
  bool completed = false;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  BodyTracking tractor;
  BodyTracking trailer;
  double yaw_rms_deg_tractor = 0.0;
  double yaw_rms_deg_trailer = 0.0;
  Slips slip_final;
  Slips slip_true_final;
  std::vector<SolverTimes> solvers;
  double control_period_us = 200000.0;  // a solve longer than this is an overrun
  std::vector<ModeChange> modes;
  std::string final_mode = "IDLE";
  std::string trace_sha256;
  // Safety, as observed at every control sample.
  double max_error_m = 0.0;
  int input_bound_violations = 0;
  bool left_corridor = false;

  void observe_safety(double tractor_error_m, double trailer_error_m, double ground_speed_mps, double corridor_m,
                      double cmd_delta_t_rad, double cmd_delta_i_rad) noexcept;
};

nlohmann::json summary_json(const RunRecord& record);

}  // namespace hitch::hil
