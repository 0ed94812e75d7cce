#include "hil/run/hil_run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

#include "hil/plant/paper_plant.hpp"
#include "hil/plant/sensors.hpp"
#include "hil/report/path_csv.hpp"
#include "hil/run/fault_injector.hpp"
#include "hil/run/fault_judge.hpp"
#include "hil/run/run_events.hpp"
#include "hil/run/run_recorder.hpp"
#include "hil/run/run_summary.hpp"
#include "hil/run/sha256_file.hpp"
#include "hil/run/trace_csv.hpp"
#include "hil/run/vehicle_side.hpp"

namespace hitch::hil {
namespace {

// Lockstep rates, in 10 ms plant ticks.
constexpr double kTick_s = 0.01;
constexpr int kGpsTicks = 5;       // 20 Hz
constexpr int kControlTicks = 20;  // 5 Hz, paper section 4
constexpr double kMovingMps = 0.05;  // spec: "moved faster than 0.05 m/s"
constexpr double kAfterStop_s = 5.0;

// The start pose: both bodies on the path (shifted sideways and turned by `initial`), the
// trailer straight behind the tractor (hitch angle zero): the trailer centre at the path's
// start and the tractor's rear axle l + L_i = 2.4 m ahead of it, consistent with beta = 0.
PlantState initial_state(const reference::Path& path, const Scenario& s, const PlantConfig& config) {
  const double behind_m = config.geometry.drawbar_length_m + config.geometry.trailer_length_m;
  const auto start = path.at(behind_m);
  const double heading = start.heading_rad + s.initial_heading_offset_deg * std::numbers::pi / 180.0;
  const double x = start.x_m - std::sin(start.heading_rad) * s.initial_lateral_offset_m;
  const double y = start.y_m + std::cos(start.heading_rad) * s.initial_lateral_offset_m;
  PlantState state;
  state.pose << x, y, heading, x - behind_m * std::cos(heading), y - behind_m * std::sin(heading), heading;
  return state;
}

double yaw_error_rad(double estimate, double truth) { return std::remainder(estimate - truth, 2.0 * std::numbers::pi); }

TraceRow trace_row(double t_s, const char* mode, const PlantState& truth, const control_stack::ControlStack& stack,
                   const AngleAndSpeedReading& measured, const ActuatorCommand& acting, const reference::Path& path) {
  TraceRow row;
  row.t_s = t_s;
  row.mode = mode;
  const auto& est = stack.estimate();
  for (int i = 0; i < 6; ++i) {
    row.true_pose[i] = truth.pose(i);
    row.est_pose[i] = est.pose(i);
  }
  row.est_mu = est.mu;
  row.est_kappa = est.kappa;
  row.est_eta = est.eta;
  row.true_mu = truth.mu;
  row.true_kappa = truth.kappa;
  row.true_eta = truth.eta;
  row.v_mps = measured.speed_mps;
  row.beta_rad = measured.hitch_angle_rad;
  row.cmd_delta_t_rad = acting.delta_t_rad;
  row.cmd_delta_i_rad = acting.delta_i_rad;
  row.delta_t_rad = measured.delta_t_rad;
  row.delta_i_rad = measured.delta_i_rad;
  row.ref_delta_t_rad = stack.steering_references().tractor_rad;
  row.ref_delta_i_rad = stack.steering_references().trailer_rad;
  const auto tractor = path.closest(truth.pose(0), truth.pose(1));
  const auto trailer = path.closest(truth.pose(3), truth.pose(4));
  row.error_tractor_m = tractor.distance_m;
  row.error_trailer_m = trailer.distance_m;
  row.segment_tractor = reference::to_string(tractor.point.kind);
  row.segment_trailer = reference::to_string(trailer.point.kind);
  row.solve_status = ocp::to_string(stack.steering_references().status);
  return row;
}

}  // namespace

RunOutcome run_scenario(const Scenario& scenario, const RunOptions& options) {
  RunOutcome outcome;
  const auto wall_start = std::chrono::steady_clock::now();
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    outcome.error = "cannot create " + options.out_dir + ": " + ec.message();
    return outcome;
  }
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  const reference::Path path(scenario.path_start, scenario.segments);
  std::string error;
  auto vehicle = VehicleSide::create(path, scenario, error);
  if (!vehicle) {
    outcome.error = error;
    return outcome;
  }
  if (!write_path_csv(options.out_dir, path, error)) {
    outcome.error = error;
    return outcome;
  }
  PlantConfig plant_config;
  PaperPlant plant(plant_config, scenario.plant, initial_state(path, scenario, plant_config));
  SensorConfig sensor_config;
  sensor_config.gps_sigma_m = scenario.plant.gps_sigma_m;
  Sensors sensors(sensor_config, seed);
  FaultInjector faults(scenario.faults, seed);
  FaultJudge judge(scenario.faults, JudgeTiming{kControlTicks * kTick_s, kGpsTicks * kTick_s, kTick_s,
                                                kSolverDeadlineMs, kEstimatorDeadlineMs});

  const std::string trace_path = options.out_dir + "/trace.csv";
  TraceCsv trace(trace_path);
  if (!trace.ok()) {
    outcome.error = "cannot write " + trace_path;
    return outcome;
  }
  const double nominal_s = path.length_m() / scenario.speed_mps;
  // Without duration_s: until 5 s after the vehicle stopped, bounded in case it never stops.
  const double limit_s = scenario.duration_s.value_or(2.0 * nominal_s + 60.0);
  const auto limit_ticks = static_cast<long>(std::lround(limit_s / kTick_s));

  RunRecord record;
  record.scenario = &scenario;
  record.seed = seed;
  RunRecorder recorder(record, static_cast<std::size_t>(limit_ticks / kControlTicks) + 2);
  SupervisorLog supervisor_log;
  double sum_sq_yaw_t = 0.0;
  double sum_sq_yaw_i = 0.0;
  std::size_t yaw_samples = 0;
  std::optional<long> stopped_tick;
  long tick = 0;
  for (; tick <= limit_ticks; ++tick) {
    const double t_s = static_cast<double>(tick) * kTick_s;
    if (options.realtime) std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(t_s));
    faults.begin_tick(t_s);
    const auto measured = sensors.angles_and_speed(plant.state());
    vehicle->sense(faults.sensors(measured), faults.crashed(GraphComponent::kLowlevel));
    if (tick % kGpsTicks == 0) {
      const auto delivery = faults.gps(sensors.gps(plant.state()), plant.state());
      const auto wall_before = std::chrono::steady_clock::now();
      const bool updated = vehicle->gps(t_s, delivery, faults.solve_extra_ms(GraphComponent::kEstimator),
                                        faults.crashed(GraphComponent::kEstimator), kGpsTicks * kTick_s);
      if (updated) recorder.estimator_solve(wall_before, faults.solve_extra_ms(GraphComponent::kEstimator) > kEstimatorDeadlineMs);
      recorder.vehicle_notices(vehicle->stack(), t_s, judge);
    }
    ControlTickResult control;
    const bool control_tick = tick % kControlTicks == 0;
    if (control_tick) {
      control = vehicle->control(faults);  // with held references (safe stop) no solve runs
      if (control.solved) recorder.solves(vehicle->stack().controllers(), control);
    }
    const ActuatorCommand sent = vehicle->supervise(t_s, faults.can());
    supervisor_log.drain(vehicle->supervisor(), record);
    const ActuatorCommand acting = faults.actuators(sent, plant.state());
    judge.observe_tick(t_s, faults, plant.state(), sent, control.missed_deadline);
    const auto& truth = plant.state();
    const double ground_speed_mps = truth.mu * truth.speed_mps;
    recorder.observe_stop(vehicle->output(), t_s, ground_speed_mps, truth.odometer_m);
    record.observe_command(acting.delta_t_rad, acting.delta_i_rad);

    if (control_tick) {
      const char* mode = supervisor::to_string(vehicle->output().mode);
      const bool tracking = supervisor::is_tracking(vehicle->output().mode);
      const auto tractor_closest = path.closest(truth.pose(0), truth.pose(1));
      const auto trailer_closest = path.closest(truth.pose(3), truth.pose(4));
      if (tracking && t_s >= scenario.settle_s) {
        record.tractor.add(tractor_closest.distance_m, tractor_closest.point.kind);
        record.trailer.add(trailer_closest.distance_m, trailer_closest.point.kind);
        const auto& est = vehicle->stack().estimate();
        const double et = yaw_error_rad(est.pose(2), truth.pose(2));
        const double ei = yaw_error_rad(est.pose(5), truth.pose(5));
        sum_sq_yaw_t += et * et;
        sum_sq_yaw_i += ei * ei;
        ++yaw_samples;
      }
      record.observe_corridor(tractor_closest.distance_m, trailer_closest.distance_m,
                              std::abs(ground_speed_mps) > kMovingMps, scenario.corridor_m);
      trace.write(trace_row(t_s, mode, truth, vehicle->stack(), measured, acting, path));
      record.sim_time_s = t_s;
      if (vehicle->output().mode == supervisor::Mode::kStopped && !stopped_tick) stopped_tick = tick;
      if (!scenario.duration_s && stopped_tick && static_cast<double>(tick - *stopped_tick) * kTick_s >= kAfterStop_s) {
        break;
      }
    }
    plant.advance(acting, kTick_s);
  }
  if (!trace.close()) {
    outcome.error = "writing " + trace_path + " failed";
    return outcome;
  }

  const auto& truth = plant.state();
  const auto& est = vehicle->stack().estimate();
  record.completed = true;
  record.final_mode = supervisor::to_string(vehicle->output().mode);
  record.yaw_rms_deg_tractor = yaw_samples ? std::sqrt(sum_sq_yaw_t / yaw_samples) * 180.0 / std::numbers::pi : 0.0;
  record.yaw_rms_deg_trailer = yaw_samples ? std::sqrt(sum_sq_yaw_i / yaw_samples) * 180.0 / std::numbers::pi : 0.0;
  record.slip_final = {est.mu, est.kappa, est.eta};
  record.slip_true_final = {truth.mu, truth.kappa, truth.eta};
  record.faults = judge.judge(faults, supervisor_log.events(), record.modes, record.sim_time_s);
  recorder.finish_stop(record.sim_time_s);
  const auto digest = sha256_file(trace_path);
  if (!digest) {
    outcome.error = "cannot read back " + trace_path;
    return outcome;
  }
  record.trace_sha256 = *digest;
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (!write_events_jsonl(options.out_dir + "/events.jsonl", supervisor_log.events(), faults, record.faults)) {
    outcome.error = "cannot write events.jsonl";
    return outcome;
  }
  outcome.summary_path = options.out_dir + "/summary.json";
  std::ofstream summary(outcome.summary_path);
  summary << summary_json(record).dump(2) << '\n';
  if (!summary) {
    outcome.error = "cannot write " + outcome.summary_path;
    return outcome;
  }
  outcome.completed = true;
  return outcome;
}

}  // namespace hitch::hil
