#include "hil/run/hil_run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <thread>

#include "contracts/dbc/dbc_parser.hpp"
#include "hil/run/hitch_dbc.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "hil/pxi/pxi_faults.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "hil/report/path_csv.hpp"
#include "hil/run/external_modes.hpp"
#include "hil/run/fault_injector.hpp"
#include "hil/run/fault_judge.hpp"
#include "hil/run/run_events.hpp"
#include "hil/run/live_faults.hpp"
#include "hil/run/run_logs.hpp"
#include "hil/run/run_mcap.hpp"
#include "hil/run/run_recorder.hpp"
#include "hil/run/run_summary.hpp"
#include "hil/run/sha256_file.hpp"
#include "hil/run/trace_csv.hpp"
#include "hil/run/vehicle_under_test.hpp"

namespace hitch::hil {
namespace {

constexpr double kTick_s = 0.01;
constexpr std::int64_t kTick_ns = 10'000'000;
constexpr int kGpsTicks = 5;       // 20 Hz
constexpr int kControlTicks = 20;  // 5 Hz, paper section 4: an external vehicle's trace rate
// An external vehicle's deadlines are its own; the judge assumes these.
constexpr double kDefaultSolverDeadlineMs = 100.0;
constexpr double kDefaultEstimatorDeadlineMs = 25.0;
constexpr double kMovingMps = 0.05;  // spec: "moved faster than 0.05 m/s"
constexpr double kAfterStop_s = 5.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long kInboxTicks = 10;  // a real-time run looks for injected faults every 100 ms

struct StartPose {
  double x_t_m = 0.0;
  double y_t_m = 0.0;
  double theta_rad = 0.0;
};

// Both bodies on the path (shifted sideways and turned by `initial`), the trailer straight
// behind the tractor: its axle at the path's start, the tractor's rear axle RJ1 + drawbar +
// RJ2-to-axle ahead of it (beta = 0).
StartPose start_pose(const reference::Path& path, const Scenario& s, const RichPlantConfig& plant) {
  const auto& g = plant.geometry;
  const double behind_m = g.rj1_behind_rear_axle_m + g.drawbar_m + g.rj2_to_trailer_axle_m;
  const auto start = path.at(behind_m);
  StartPose pose;
  pose.theta_rad = start.heading_rad + s.initial_heading_offset_deg * std::numbers::pi / 180.0;
  pose.x_t_m = start.x_m - std::sin(start.heading_rad) * s.initial_lateral_offset_m;
  pose.y_t_m = start.y_m + std::cos(start.heading_rad) * s.initial_lateral_offset_m;
  return pose;
}

double yaw_error_rad(double estimate, double truth) { return std::remainder(estimate - truth, 2.0 * std::numbers::pi); }

TraceRow trace_row(double t_s, const char* mode, const VehicleObservation* v, const PlantState& truth,
                   const PlantInputs& acting, const reference::Path& path) {
  TraceRow row;
  row.t_s = t_s;
  row.mode = mode;
  for (int i = 0; i < 6; ++i) row.true_pose[i] = truth.pose(i);
  row.true_mu = truth.mu;
  row.true_kappa = truth.kappa;
  row.true_eta = truth.eta;
  row.true_drawbar_lateral_n = truth.drawbar_lateral_n;
  row.cmd_delta_t_rad = acting.tractor_steer_ref_rad;
  row.cmd_delta_i_rad = acting.trailer_steer_ref_rad;
  if (v != nullptr) {
    for (int i = 0; i < 6; ++i) row.est_pose[i] = v->est_pose[static_cast<std::size_t>(i)];
    row.est_mu = v->est_mu;
    row.est_kappa = v->est_kappa;
    row.est_eta = v->est_eta;
    row.v_mps = v->measured.speed_mps;
    row.beta_rad = v->measured.hitch_angle_rad;
    row.delta_t_rad = v->measured.tractor_steering_rad;
    row.delta_i_rad = v->measured.trailer_steering_rad;
    row.ref_delta_t_rad = v->ref_delta_t_rad;
    row.ref_delta_i_rad = v->ref_delta_i_rad;
    row.solve_status = contracts::to_string(v->ref_status);
    row.est_drms_t_m = v->est_tractor_drms_m;
    row.est_drms_i_m = v->est_trailer_drms_m;
    row.est_mu_std = v->est_mu_std;
    row.est_kappa_std = v->est_kappa_std;
    row.est_eta_std = v->est_eta_std;
  } else {
    for (double& e : row.est_pose) e = kNaN;
    row.est_mu = row.est_kappa = row.est_eta = kNaN;
    row.v_mps = row.beta_rad = row.delta_t_rad = row.delta_i_rad = kNaN;
    row.ref_delta_t_rad = row.ref_delta_i_rad = kNaN;
    row.solve_status = "external";
    row.est_drms_t_m = row.est_drms_i_m = kNaN;
    row.est_mu_std = row.est_kappa_std = row.est_eta_std = kNaN;
  }
  const auto tractor = path.closest(truth.pose(0), truth.pose(1));
  const auto trailer = path.closest(truth.pose(3), truth.pose(4));
  row.error_tractor_m = tractor.distance_m;
  row.error_trailer_m = trailer.distance_m;
  row.segment_tractor = reference::to_string(tractor.point.kind);
  row.segment_trailer = reference::to_string(trailer.point.kind);
  return row;
}

// The stable names an external vehicle connects to: OUT/gps-tractor, OUT/gps-trailer.
bool link_serial_lines(const std::string& out_dir, const pxi::PxiHil& hil, std::string& error) {
  const std::pair<const char*, pxi::GpsAntenna> links[] = {{"gps-tractor", pxi::GpsAntenna::kTractor},
                                                            {"gps-trailer", pxi::GpsAntenna::kTrailer}};
  for (const auto& [name, antenna] : links) {
    const std::filesystem::path link = std::filesystem::path(out_dir) / name;
    std::error_code ec;
    std::filesystem::remove(link, ec);
    std::filesystem::create_symlink(hil.serial_path(antenna), link, ec);
    if (ec) {
      error = "cannot link " + link.string() + " to " + hil.serial_path(antenna) + ": " + ec.message();
      return false;
    }
  }
  return true;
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
  if (options.external_vehicle && !options.realtime) {
    outcome.error = "an external vehicle needs --realtime";
    return outcome;
  }
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  std::string error;
  const auto built_path = reference::Path::create(scenario.path_start, scenario.segments, error);
  if (!built_path) {
    outcome.error = "path: " + error;
    return outcome;
  }
  const reference::Path& path = *built_path;
  can_bus::CanDatabase database;
  if (const auto parsed = can_bus::parse_dbc(kHitchDbc, database); !parsed.ok) {
    outcome.error = "schemas/hitch.dbc:" + std::to_string(parsed.line) + ": " + parsed.message;
    return outcome;
  }
  const RichPlantConfig plant_config = rich_plant_config_from(scenario.plant, seed);
  if (const char* problem = validate(plant_config); *problem != '\0') {
    outcome.error = std::string("plant: ") + problem;
    return outcome;
  }
  if (!write_path_csv(options.out_dir, path, error)) {
    outcome.error = error;
    return outcome;
  }
  const StartPose pose = start_pose(path, scenario, plant_config);
  TractorTrailerPlant plant(plant_config, pose.x_t_m, pose.y_t_m, pose.theta_rad);
  auto pxi_config = pxi::pxi_config_from(
      plant_config, options.realtime ? pxi::PxiTransport::kRealTime : pxi::PxiTransport::kLockstep, options.out_dir);
  pxi_config.unix_time_at_zero_s = scenario.start_utc_unix_s;
  // Declared before the devices, so that it runs after they close, on every way out.
  RunEndCleanup cleanup(options.out_dir);
  if (options.realtime) {
    pxi_config.broker_socket_path = options.out_dir + "/can.sock";
    cleanup.add("can.sock");
  }
  if (options.external_vehicle) {
    cleanup.add("gps-tractor");
    cleanup.add("gps-trailer");
  }
  auto hil = pxi::PxiHil::create(database, pxi_config, error);
  if (!hil) {
    outcome.error = "pxi: " + error;
    return outcome;
  }
  pxi::PxiFaults io_faults;
  if (error = io_faults.configure(scenario.faults, database); !error.empty()) {
    outcome.error = scenario.file + ": " + error;
    return outcome;
  }
  FaultInjector faults(scenario.faults);
  std::unique_ptr<VehicleUnderTest> vehicle;
  if (!options.external_vehicle) {
    VehicleContext context;
    context.scenario = &scenario;
    context.path = &path;
    context.database = &database;
    context.plant = &plant_config;
    context.hil = hil.get();
    context.pxi = &pxi_config;
    context.realtime = options.realtime;
    context.deployment = options.deployment;
    context.record_path = options.record_path;
    const VehicleFactory& make = options.make_vehicle ? options.make_vehicle : default_vehicle_factory();
    if (!make) {
      outcome.error = "no vehicle to run: the program installed no vehicle factory";
      return outcome;
    }
    vehicle = make(context, error);
    if (!vehicle) {
      outcome.error = error;
      outcome.vehicle_refused = true;
      return outcome;
    }
    if (vehicle->base_period_ns() != kTick_ns) {
      outcome.error = "the vehicle's deployment must tick at 100 Hz (the HIL's 10 ms step)";
      return outcome;
    }
  } else if (!link_serial_lines(options.out_dir, *hil, error)) {
    outcome.error = error;
    return outcome;
  }
  // An external vehicle's modes, from what it publishes.
  std::optional<ExternalModes> external_modes;
  if (options.external_vehicle && options.vehicle_dds) {
    external_modes.emplace();
    if (!external_modes->open(*options.vehicle_dds, error)) {
      outcome.error = "the external vehicle's DDS: " + error;
      return outcome;
    }
  }
  // The control period is the vehicle's (its deployment's control rate group).
  const int control_ticks = vehicle ? vehicle->control_every_ticks() : kControlTicks;
  FaultJudge judge(scenario.faults,
                   JudgeTiming{control_ticks * kTick_s, kGpsTicks * kTick_s, kTick_s,
                               vehicle ? vehicle->solver_deadline_ms() : kDefaultSolverDeadlineMs,
                               vehicle ? vehicle->estimator_deadline_ms() : kDefaultEstimatorDeadlineMs});

  const std::string trace_path = options.out_dir + "/trace.csv";
  TraceCsv trace(trace_path);
  if (!trace.ok()) {
    outcome.error = "cannot write " + trace_path;
    return outcome;
  }
  RunMcap mcap;
  if (!mcap.open(options.out_dir + "/run.mcap",
                 mcap_run_info(scenario, path, plant_config, pxi_config, seed, options.realtime), error)) {
    outcome.error = error;
    return outcome;
  }
  const double nominal_s = path.length_m() / scenario.speed_mps;
  // Without duration_s: until 5 s after the vehicle stopped, bounded in case it never stops.
  const double limit_s = scenario.duration_s.value_or(2.0 * nominal_s + 60.0);
  const auto limit_ticks = static_cast<long>(std::lround(limit_s / kTick_s));

  RunRecord record;
  record.scenario = &scenario;
  record.seed = seed;
  record.availability.path_length_m = path.length_m();
  RunRecorder recorder(record, static_cast<std::size_t>(limit_ticks / control_ticks) + 2);
  SupervisorLog supervisor_log;
  double sum_sq_yaw_t = 0.0;
  double sum_sq_yaw_i = 0.0;
  std::size_t yaw_samples = 0;
  long stopped_tick = -1;  // the control tick the end condition began at
  std::array<bool, kGraphComponents> missed{};
  const supervisor::SupervisorOutput idle_output{};
  if (options.on_ready) options.on_ready(options.out_dir);
  // A real-time run takes faults while it goes on (hitch hil inject).
  std::optional<LiveFaultInbox> inbox;
  if (options.realtime) inbox.emplace(options.out_dir);
  const auto clock_start = std::chrono::steady_clock::now();
  bool interrupted = false;
  for (long tick = 0; tick <= limit_ticks; ++tick) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      interrupted = true;
      break;
    }
    const double t_s = static_cast<double>(tick) * kTick_s;
    const std::int64_t now_ns = tick * kTick_ns;
    if (options.realtime) std::this_thread::sleep_until(clock_start + std::chrono::nanoseconds(now_ns));
    if (inbox && tick % kInboxTicks == 0) {
      inbox->take(t_s, [&](const FaultSpec& f) {
        std::string refused = io_faults.add(f, database);
        if (refused.empty()) {
          faults.add(f);
          judge.add(f);
        }
        return refused;
      });
    }
    faults.begin_tick(t_s);
    faults.hold_at_onset(plant.paper_view());
    io_faults.apply(t_s, now_ns, *hil, plant);
    hil->sense(now_ns, plant);
    if (vehicle) {
      std::array<double, kGraphComponents> extra_ms{};
      std::array<bool, kGraphComponents> crashed{};
      for (int c = 0; c < kGraphComponents; ++c) {
        extra_ms[static_cast<std::size_t>(c)] = faults.solve_extra_ms(static_cast<GraphComponent>(c));
        crashed[static_cast<std::size_t>(c)] = faults.crashed(static_cast<GraphComponent>(c));
      }
      vehicle->set_faults(extra_ms, crashed);
      vehicle->step(now_ns);
      const auto& r = vehicle->observation();
      if (r.estimator_updated || r.estimator_missed_deadline) {
        recorder.estimator_solve(r.estimator_solve_us, r.estimator_updated, r.estimator_missed_deadline);
      }
      if (r.estimator_updated || tick % kGpsTicks == 0) recorder.vehicle_notices(r, t_s, judge);
      missed = r.missed_deadline;
      recorder.solves(std::span<const SolveReport>(r.solves.data(), static_cast<std::size_t>(r.solve_count)));
      supervisor_log.drain(r.events, record);
      mcap.events(r.events);
    } else if (external_modes) {
      external_modes->poll(t_s, record.modes);
    }
    const PlantInputs acting = hil->actuate(now_ns, plant);
    const PlantState truth = plant.paper_view();
    ActuatorCommand sent;
    if (vehicle) {
      sent.delta_t_rad = vehicle->observation().sent_delta_t_rad;
      sent.delta_i_rad = vehicle->observation().sent_delta_i_rad;
    } else {
      sent.delta_t_rad = acting.tractor_steer_ref_rad;
      sent.delta_i_rad = acting.trailer_steer_ref_rad;
    }
    for (std::size_t i = 0; i < faults.faults().size(); ++i) {
      if (faults.faults()[i].kind == FaultKind::kSensorStuck && faults.active(i)) {
        judge.stuck_reading(i, pxi::PxiFaults::stuck_reading(*hil, faults.faults()[i].sensor));
      }
    }
    judge.observe_tick(t_s, faults, truth, sent, missed);
    const double ground_speed_mps = truth.mu * truth.speed_mps;
    const auto& output = vehicle ? vehicle->observation().output : idle_output;
    recorder.observe_stop(output, t_s, ground_speed_mps, truth.odometer_m);
    record.observe_command(acting.tractor_steer_ref_rad, acting.trailer_steer_ref_rad);

    if (tick % control_ticks == 0) {
      const bool tracking = vehicle ? supervisor::is_tracking(output.mode) : ground_speed_mps > kMovingMps;
      const auto tractor_closest = path.closest(truth.pose(0), truth.pose(1));
      const auto trailer_closest = path.closest(truth.pose(3), truth.pose(4));
      if (tracking && t_s >= scenario.settle_s) {
        record.tractor.add(tractor_closest.distance_m, tractor_closest.point.kind);
        record.trailer.add(trailer_closest.distance_m, trailer_closest.point.kind);
        record.slip_true_final = {truth.mu, truth.kappa, truth.eta};
        if (vehicle) {
          const auto& est = vehicle->observation();
          record.slip_final = {est.est_mu, est.est_kappa, est.est_eta};
          const double et = yaw_error_rad(est.est_pose[2], truth.pose(2));
          const double ei = yaw_error_rad(est.est_pose[5], truth.pose(5));
          sum_sq_yaw_t += et * et;
          sum_sq_yaw_i += ei * ei;
          ++yaw_samples;
          record.estimation.observe(t_s, tractor_closest.point.kind == reference::SegmentKind::kCurve,
                                    {SlipObservation{est.est_mu, est.est_mu_std, truth.mu},
                                     SlipObservation{est.est_kappa, est.est_kappa_std, truth.kappa},
                                     SlipObservation{est.est_eta, est.est_eta_std, truth.eta}});
        }
      }
      record.availability.observe_progress(tractor_closest.point.s_m);
      record.observe_corridor(tractor_closest.distance_m, trailer_closest.distance_m,
                              std::abs(ground_speed_mps) > kMovingMps, scenario.corridor_m);
      const char* mode = vehicle           ? supervisor::to_string(output.mode)
                         : external_modes ? contracts::to_string(external_modes->mode())
                                          : "IDLE";
      const TraceRow row = trace_row(t_s, mode,
                                     vehicle ? &vehicle->observation() : nullptr, truth, acting, path);
      trace.write(row);
      mcap.sample(row, output, vehicle != nullptr);
      record.sim_time_s = t_s;
      // The end: STOPPED (an external vehicle: at rest at the path's end) for 5 s.
      const bool stopped = vehicle ? output.mode == supervisor::Mode::kStopped
                                   : std::abs(ground_speed_mps) < kMovingMps &&
                                         tractor_closest.point.s_m >= path.length_m() - 0.5;
      if (stopped && stopped_tick < 0) stopped_tick = tick;
      if (!stopped) stopped_tick = -1;
      if (!scenario.duration_s && stopped_tick >= 0 && static_cast<double>(tick - stopped_tick) * kTick_s >= kAfterStop_s) {
        break;
      }
    }
    plant.advance(acting, kTick_s);
  }
  if (!trace.close()) {
    outcome.error = "writing " + trace_path + " failed";
    return outcome;
  }
  if (!mcap.close(error)) {
    outcome.error = error;
    return outcome;
  }
  if (!hil->close(error)) {
    outcome.error = "pxi logs: " + error;
    return outcome;
  }

  const PlantState truth = plant.paper_view();
  record.completed = !interrupted;
  record.interrupted = interrupted;
  record.final_mode = vehicle           ? supervisor::to_string(vehicle->observation().output.mode)
                      : external_modes ? contracts::to_string(external_modes->mode())
                                       : "IDLE";
  record.yaw_rms_deg_tractor = yaw_samples ? std::sqrt(sum_sq_yaw_t / yaw_samples) * 180.0 / std::numbers::pi : 0.0;
  record.yaw_rms_deg_trailer = yaw_samples ? std::sqrt(sum_sq_yaw_i / yaw_samples) * 180.0 / std::numbers::pi : 0.0;
  if (yaw_samples == 0) {  // never tracked: the end of the run
    if (vehicle) {
      const auto& est = vehicle->observation();
      record.slip_final = {est.est_mu, est.est_kappa, est.est_eta};
    }
    record.slip_true_final = {truth.mu, truth.kappa, truth.eta};
  }
  record.faults = judge.judge(faults, supervisor_log.events(), record.modes, record.sim_time_s);
  recorder.finish_stop(record.sim_time_s);
  const auto digest = sha256_file(trace_path);
  if (!digest) {
    outcome.error = "cannot read back " + trace_path;
    return outcome;
  }
  record.trace_sha256 = *digest;
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (!write_events_jsonl(options.out_dir + "/events.jsonl", supervisor_log.events(), faults, record.faults,
                          record.estimator_events)) {
    outcome.error = "cannot write events.jsonl";
    return outcome;
  }
  outcome.summary_path = options.out_dir + "/summary.json";
  nlohmann::json summary_doc = summary_json(record);
  outcome.bulky_logs_kept =
      interrupted || keeps_bulky_logs(options.keep_logs, summary_doc["safety"]["unsafe"].get<bool>());
  summary_doc["logs"] = {{"keep", to_string(options.keep_logs)}, {"bulky_kept", outcome.bulky_logs_kept}};
  std::ofstream summary(outcome.summary_path);
  summary << summary_doc.dump(2) << '\n';
  summary.close();
  if (!summary) {
    outcome.error = "cannot write " + outcome.summary_path;
    return outcome;
  }
  if (!interrupted && options.on_outputs_written && !options.on_outputs_written(options.out_dir, error)) {
    outcome.error = error;
    return outcome;
  }
  if (!outcome.bulky_logs_kept && !remove_bulky_logs(options.out_dir, error)) {
    outcome.error = error;
    return outcome;
  }
  outcome.completed = !interrupted;
  outcome.interrupted = interrupted;
  return outcome;
}

}  // namespace hitch::hil
