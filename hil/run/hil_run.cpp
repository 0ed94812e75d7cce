#include "hil/run/hil_run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "components/control_stack/control_stack.hpp"
#include "hil/plant/paper_plant.hpp"
#include "hil/plant/sensors.hpp"
#include "hil/run/run_summary.hpp"
#include "hil/run/sha256_file.hpp"
#include "hil/run/trace_csv.hpp"

namespace hitch::hil {
namespace {

// Lockstep rates, in 10 ms plant ticks.
constexpr double kTick_s = 0.01;
constexpr int kGpsTicks = 5;       // 20 Hz
constexpr int kControlTicks = 20;  // 5 Hz, paper section 4
constexpr double kStandstillMps = 0.02;
constexpr double kAfterStop_s = 5.0;

// The one wall clock of the run: measures solve times and wall_time_s, never feeds the trace.
class WallClock final : public ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

control_stack::ControllerSetKind controller_kind(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kCentralized: return control_stack::ControllerSetKind::kCentralized;
    case ControllerKind::kDecentralized: return control_stack::ControllerSetKind::kDecentralized;
    case ControllerKind::kCooperative: break;
  }
  return control_stack::ControllerSetKind::kCooperative;
}

const char* tracking_mode(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kCentralized: return "CENTRALIZED";
    case ControllerKind::kDecentralized: return "DECENTRALIZED";
    case ControllerKind::kCooperative: break;
  }
  return "COOPERATIVE";
}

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

bool write_events(const std::string& path, const std::vector<ModeChange>& modes) {
  std::ofstream out(path);
  for (const auto& m : modes) {
    out << nlohmann::json{{"t_s", m.t_s}, {"source", "hil"}, {"event", "mode"}, {"mode", m.mode}, {"reason", m.reason}}
               .dump()
        << '\n';
  }
  return static_cast<bool>(out);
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

  control_stack::ControlStackConfig stack_config;
  stack_config.controller = controller_kind(scenario.controller);
  stack_config.reference_mode = scenario.reference;
  stack_config.planned_speed_mps = scenario.speed_mps;
  stack_config.lowlevel_sample_s = kTick_s;
  std::string error;
  auto stack = control_stack::ControlStack::create(path, stack_config, error);
  if (!stack) {
    outcome.error = "control stack: " + error;
    return outcome;
  }

  PlantConfig plant_config;
  PaperPlant plant(plant_config, scenario.plant, initial_state(path, scenario, plant_config));
  SensorConfig sensor_config;
  sensor_config.gps_sigma_m = scenario.plant.gps_sigma_m;
  Sensors sensors(sensor_config, seed);

  const std::string trace_path = options.out_dir + "/trace.csv";
  TraceCsv trace(trace_path);
  if (!trace.ok()) {
    outcome.error = "cannot write " + trace_path;
    return outcome;
  }

  const double nominal_s = path.length_m() / scenario.speed_mps;
  // Without duration_s: until standstill at the path's end plus 5 s, bounded in case it never stops.
  const double limit_s = scenario.duration_s.value_or(2.0 * nominal_s + 60.0);
  const auto limit_ticks = static_cast<long>(std::lround(limit_s / kTick_s));

  RunRecord record;
  record.modes.push_back({0.0, tracking_mode(scenario.controller), "engaged"});
  const char* mode = tracking_mode(scenario.controller);
  bool tracking = true;
  bool braking = false;
  std::optional<long> stop_tick;
  const std::size_t expected_samples = static_cast<std::size_t>(limit_ticks / kControlTicks) + 2;
  for (int i = 0; i < stack->controllers().component_count(); ++i) {
    record.solvers.push_back({stack->controllers().component_name(i), {}});
    record.solvers.back().solve_us.reserve(expected_samples);
  }
  const WallClock wall_clock;
  const double braking_distance_m =
      scenario.speed_mps * plant_config.speed_lag_s +
      scenario.speed_mps * scenario.speed_mps / (2.0 * plant_config.acceleration_limit_mps2);

  auto sense = [&] {
    const auto r = sensors.angles_and_speed(plant.state());
    return control_stack::SensorSample{r.delta_t_rad, r.delta_i_rad, r.hitch_angle_rad, r.speed_mps};
  };
  auto fix = [&] {
    const auto g = sensors.gps(plant.state());
    return control_stack::GpsPositions{g.tractor_x_m, g.tractor_y_m, g.trailer_x_m, g.trailer_y_m};
  };
  stack->start(fix(), sense());

  ActuatorCommand command;
  command.speed_mps = scenario.speed_mps;
  control_stack::ControlSample control;
  double sum_sq_yaw_t = 0.0;
  double sum_sq_yaw_i = 0.0;
  std::size_t yaw_samples = 0;
  long tick = 0;
  for (; tick <= limit_ticks; ++tick) {
    const double t_s = static_cast<double>(tick) * kTick_s;
    if (options.realtime) std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(t_s));
    const auto sample = sense();
    const auto steering = stack->sense_step(sample);
    command.delta_t_rad = steering.delta_t_rad;
    command.delta_i_rad = steering.delta_i_rad;
    if (tick > 0 && tick % kGpsTicks == 0) stack->gps_step(fix(), kGpsTicks * kTick_s);

    if (tick % kControlTicks == 0) {
      if (tracking) {
        control = stack->control_step(&wall_clock);
        for (std::size_t c = 0; c < record.solvers.size(); ++c) {
          record.solvers[c].solve_us.push_back(
              static_cast<double>(stack->controllers().last_solve_ns(static_cast<int>(c))) * 1e-3);
        }
        if (!braking && control.tractor_progress_m >= path.length_m() - braking_distance_m) braking = true;
        if (braking) command.speed_mps = 0.0;
        if (braking && stack->filtered_speed_mps() < kStandstillMps) {
          tracking = false;
          mode = "STOPPED";
          record.modes.push_back({t_s, mode, "path_complete"});
          stop_tick = tick;
        }
      }
      const auto& truth = plant.state();
      const auto& est = stack->estimate();
      const auto tractor_closest = path.closest(truth.pose(0), truth.pose(1));
      const auto trailer_closest = path.closest(truth.pose(3), truth.pose(4));
      if (tracking && t_s >= scenario.settle_s) {
        record.tractor.add(tractor_closest.distance_m, tractor_closest.point.kind);
        record.trailer.add(trailer_closest.distance_m, trailer_closest.point.kind);
        const double et = yaw_error_rad(est.pose(2), truth.pose(2));
        const double ei = yaw_error_rad(est.pose(5), truth.pose(5));
        sum_sq_yaw_t += et * et;
        sum_sq_yaw_i += ei * ei;
        ++yaw_samples;
      }
      record.observe_safety(tractor_closest.distance_m, trailer_closest.distance_m, truth.mu * truth.speed_mps,
                            scenario.corridor_m, command.delta_t_rad, command.delta_i_rad);

      TraceRow row;
      row.t_s = t_s;
      row.mode = mode;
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
      row.v_mps = sample.speed_mps;
      row.beta_rad = sample.hitch_angle_rad;
      row.cmd_delta_t_rad = command.delta_t_rad;
      row.cmd_delta_i_rad = command.delta_i_rad;
      row.delta_t_rad = sample.delta_t_rad;
      row.delta_i_rad = sample.delta_i_rad;
      row.ref_delta_t_rad = control.steering.tractor_rad;
      row.ref_delta_i_rad = control.steering.trailer_rad;
      row.error_tractor_m = tractor_closest.distance_m;
      row.error_trailer_m = trailer_closest.distance_m;
      row.segment_tractor = reference::to_string(tractor_closest.point.kind);
      row.segment_trailer = reference::to_string(trailer_closest.point.kind);
      row.solve_status = ocp::to_string(control.steering.status);
      trace.write(row);
      record.sim_time_s = t_s;

      if (!scenario.duration_s && stop_tick &&
          static_cast<double>(tick - *stop_tick) * kTick_s >= kAfterStop_s) {
        break;
      }
    }
    plant.advance(command, kTick_s);
  }
  if (!trace.close()) {
    outcome.error = "writing " + trace_path + " failed";
    return outcome;
  }

  const auto& truth = plant.state();
  const auto& est = stack->estimate();
  record.scenario = &scenario;
  record.seed = seed;
  record.completed = true;
  record.final_mode = mode;
  record.yaw_rms_deg_tractor = yaw_samples ? std::sqrt(sum_sq_yaw_t / yaw_samples) * 180.0 / std::numbers::pi : 0.0;
  record.yaw_rms_deg_trailer = yaw_samples ? std::sqrt(sum_sq_yaw_i / yaw_samples) * 180.0 / std::numbers::pi : 0.0;
  record.slip_final = {est.mu, est.kappa, est.eta};
  record.slip_true_final = {truth.mu, truth.kappa, truth.eta};
  record.control_period_us = kControlTicks * kTick_s * 1e6;
  const auto digest = sha256_file(trace_path);
  if (!digest) {
    outcome.error = "cannot read back " + trace_path;
    return outcome;
  }
  record.trace_sha256 = *digest;
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (!write_events(options.out_dir + "/events.jsonl", record.modes)) {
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
