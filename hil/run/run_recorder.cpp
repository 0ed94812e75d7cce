#include "hil/run/run_recorder.hpp"

#include <cmath>
#include <cstring>

namespace hitch::hil {
namespace {

constexpr double kStandstillMps = 0.05;  // the spec's "moving" threshold
constexpr double kStopDecelMps2 = 0.5;   // spec: standstill within speed / 0.5 m/s^2 + 2 s
constexpr double kStopMargin_s = 2.0;

constexpr const char* kChannelNames[4] = {"tractor_steering", "trailer_steering",
                                                                       "hitch_angle", "speed"};

// What an operator did (the HIL has none; an operator request of a test or `hitch command`):
// a resume, stop or mode request that changed the mode, or an acknowledgement that released a latch.
bool is_operator_action(const supervisor::SupervisorEvent& e) {
  using supervisor::SupervisorEventKind;
  if (e.kind == SupervisorEventKind::kModeChange && e.from != e.to) {
    return std::strcmp(e.reason, "resumed") == 0 || std::strcmp(e.reason, "operator_stop") == 0 ||
           std::strcmp(e.reason, "operator_mode") == 0;
  }
  return e.kind == SupervisorEventKind::kFaultReleased && std::strcmp(e.reason, "acknowledged") == 0;
}

}  // namespace

RunRecorder::RunRecorder(RunRecord& record, std::size_t expected_samples)
    : record_(record), expected_samples_(expected_samples) {}

SolverTimes& RunRecorder::solver(const char* component) {
  for (auto& s : record_.solvers) {
    if (s.component == component) return s;
  }
  record_.solvers.push_back({component, {}, 0});
  record_.solvers.back().solve_us.reserve(expected_samples_ * 4);
  return record_.solvers.back();
}

void RunRecorder::estimator_solve(double solve_us, bool updated, bool missed_deadline) {
  auto& s = solver("estimator");
  if (updated) s.solve_us.push_back(solve_us);
  if (missed_deadline) ++s.deadline_misses;
}

void RunRecorder::solves(std::span<const SolveReport> solves) {
  for (const SolveReport& r : solves) {
    auto& s = solver(r.component);
    if (r.solved) s.solve_us.push_back(r.solve_us);
    if (r.missed_deadline) ++s.deadline_misses;
  }
}

void RunRecorder::vehicle_notices(const VehicleObservation& vehicle, double t_s, FaultJudge& judge) {
  for (std::size_t c = 0; c < rejected_before_.size(); ++c) {
    const auto n = vehicle.sensor_rejections[c];
    if (n > rejected_before_[c]) judge.notice({t_s, "sensor_window", kChannelNames[c]});
    rejected_before_[c] = n;
  }
  if (vehicle.estimator_rejected_gps) judge.notice({t_s, "estimator", "gps"});
  if (vehicle.est_prior_resets > prior_resets_before_) record_.estimator_events.push_back({t_s, vehicle.est_prior_resets});
  prior_resets_before_ = vehicle.est_prior_resets;
}

void RunRecorder::observe_stop(const supervisor::SupervisorOutput& out, double t_s, double ground_speed_mps,
                               double odometer_m) {
  auto& stop = record_.stop;
  if (std::isfinite(out.stop_requested_at_s) && out.stop_requested_at_s != last_request_s_) {
    last_request_s_ = out.stop_requested_at_s;
    stop = StopRecord{};
    stop.requested_at_s = out.stop_requested_at_s;
    stop.speed_at_request_mps = std::abs(ground_speed_mps);
    stop.odometer_at_request_m = odometer_m;
  }
  if (stop.requested_at_s && !stop.standstill_at_s && std::abs(ground_speed_mps) < kStandstillMps) {
    stop.standstill_at_s = t_s;
    stop.distance_m = odometer_m - stop.odometer_at_request_m;
  }
}

void RunRecorder::finish_stop(double run_end_s) {
  auto& stop = record_.stop;
  if (!stop.requested_at_s) return;
  const double deadline_s = *stop.requested_at_s + stop.speed_at_request_mps / kStopDecelMps2 + kStopMargin_s;
  stop.late = stop.standstill_at_s ? *stop.standstill_at_s > deadline_s + 1e-9 : run_end_s >= deadline_s;
}

void SupervisorLog::drain(std::span<const supervisor::SupervisorEvent> events, RunRecord& record) {
  for (const supervisor::SupervisorEvent& e : events) {
    events_.push_back(e);
    if (e.kind == supervisor::SupervisorEventKind::kModeChange && e.from != e.to) {
      record.modes.push_back({e.t_s, supervisor::to_string(e.to), e.reason});
    }
    if (is_operator_action(e)) ++record.availability.operator_actions;
  }
}

}  // namespace hitch::hil
