#include "supervisor/supervisor.hpp"

#include <algorithm>
#include <cmath>

#include "supervisor/estimated_speed.hpp"
#include "supervisor/fault_table.hpp"
#include "supervisor/mode_arbiter.hpp"
#include "supervisor/monitors/actuator_monitor.hpp"
#include "supervisor/monitors/can_monitor.hpp"
#include "supervisor/monitors/constraint_monitor.hpp"
#include "supervisor/monitors/estimator_monitor.hpp"
#include "supervisor/monitors/gps_monitor.hpp"
#include "supervisor/monitors/health_monitor.hpp"
#include "supervisor/monitors/input_monitor.hpp"
#include "supervisor/monitors/solver_monitor.hpp"
#include "supervisor/monitors/stuck_sensor_monitor.hpp"
#include "supervisor/monitors/timing.hpp"

namespace hitch::supervisor {

struct Supervisor::State {
  explicit State(const SupervisorConfig& c)
      : config(c),
        reporter(config.faults),
        gps(config.gps),
        estimator(config.estimator, config.gps),
        solver(config.solver),
        input(config.health, config.can),
        constraints(config.constraints),
        tracking(config.tracking),
        actuator(config.actuator, config.measurement_filter_s),
        stuck(config.stuck_sensor),
        health(config.health),
        can(config.can),
        faults(config),
        arbiter(config),
        stop_ramp(config.safe_stop),
        estimated_speed(config.stuck_sensor.ground_speed_window_s) {}

  SupervisorConfig config;
  FaultReporter reporter;
  GpsMonitor gps;
  EstimatorMonitor estimator;
  SolverMonitor solver;
  InputMonitor input;
  ConstraintMonitor constraints;
  TrackingMonitor tracking;
  ActuatorMonitor actuator;
  StuckSensorMonitor stuck;
  HealthMonitor health;
  CanMonitor can;
  FaultTable faults;
  ModeArbiter arbiter;
  StopRamp stop_ramp;
  EstimatedSpeed estimated_speed;
  SupervisorEventRing events;
  std::array<RestartBudget, kMaxRestartSlots> restarts{};

  bool started = false;
  double start_s = 0.0;
  double last_t_s = 0.0;
  bool mode_changed = false;
  std::size_t bad_time = 0;
  std::array<LowPass, 4> filters{};  // speed, hitch angle, tractor and trailer steering
  AppliedCommand applied;
  bool stop_steering_pending = false;  // applied's steering is the stop's, heard a step later
  double last_finite_cmd_tractor_rad = 0.0;
  double last_finite_cmd_trailer_rad = 0.0;
  SupervisorOutput output{};  // zeroed: its padding is the same in every run (a record compares bit for bit)

  const SupervisorOutput& step(const SupervisorInputs& in, double t_s) noexcept;
  // A subject of a held sensor_stuck whose policy rides it through.
  bool rides_through_stuck(const char* subject) const noexcept;
  void enter_safe_stop(double t_s, bool estimate_valid, double speed_mps) noexcept;
};

namespace {

bool pose_finite(const EstimatorInput& est) noexcept {
  return std::isfinite(est.tractor_x_m) && std::isfinite(est.tractor_y_m) && std::isfinite(est.tractor_yaw_rad);
}

double clamp_command(double command_rad, double bound_rad, double& last_finite_rad, bool& clamped) noexcept {
  if (!std::isfinite(command_rad)) {
    clamped = true;
    return last_finite_rad;
  }
  const double out = std::clamp(command_rad, -bound_rad, bound_rad);
  if (out != command_rad) clamped = true;
  last_finite_rad = out;
  return out;
}

}  // namespace

void Supervisor::State::enter_safe_stop(double t_s, bool estimate_valid, double speed_mps) noexcept {
  stop_ramp.begin(t_s, speed_mps, estimate_valid);
  output.stop_requested_at_s = t_s;
  output.stop_request_speed_mps = speed_mps;
  output.standstill_at_s = kNotYet;
  output.stop_distance_m = 0.0;
}

const SupervisorOutput& Supervisor::State::step(const SupervisorInputs& in, double t_s) noexcept {
  if (!std::isfinite(t_s) || (started && t_s < last_t_s)) {
    ++bad_time;
    return output;
  }
  if (!started) {
    started = true;
    start_s = t_s;
    last_t_s = t_s;
  }
  const double dt_s = t_s - last_t_s;
  last_t_s = t_s;
  if (stop_steering_pending) {
    // The safe-stop controller steps after the supervisor: what it commanded in the last
    // SAFE_STOP step arrives now, in time for the monitors that judge the applied command.
    applied.tractor_steering_rad = in.safe_stop.present ? in.safe_stop.tractor_steering_rad : 0.0;
    applied.trailer_steering_rad = in.safe_stop.present ? in.safe_stop.trailer_steering_rad : 0.0;
    stop_steering_pending = false;
  }

  const double tau_s = config.measurement_filter_s;
  MonitorContext ctx;
  ctx.t_s = t_s;
  ctx.dt_s = dt_s;
  ctx.start_s = start_s;
  ctx.mode = arbiter.mode();
  ctx.mode_changed = mode_changed;
  ctx.speed_limit_mps = output.speed_limit_mps;
  ctx.applied = applied;
  ctx.filtered.speed_mps = filters[0].update(in.measured.speed_mps, dt_s, tau_s);
  ctx.filtered.hitch_angle_rad = filters[1].update(in.measured.hitch_angle_rad, dt_s, tau_s);
  ctx.filtered.tractor_steering_rad = filters[2].update(in.measured.tractor_steering_rad, dt_s, tau_s);
  ctx.filtered.trailer_steering_rad = filters[3].update(in.measured.trailer_steering_rad, dt_s, tau_s);
  ctx.speed_in_use_mps = output.speed_from_estimate && std::isfinite(output.estimated_speed_mps)
                             ? output.estimated_speed_mps
                             : ctx.filtered.speed_mps;

  reporter.begin_tick();
  ctx.estimate_valid = estimator.evaluate(in, ctx, reporter);
  can.evaluate(in, ctx, reporter);
  ctx.measurements_held = reporter[Fault::kCanMessageLost].active || reporter[Fault::kCanBusOff].active;
  ctx.measurement_age_s = can.oldest_age_s();
  input.evaluate(in, ctx, reporter);
  gps.evaluate(in, ctx, reporter);
  solver.evaluate(in, ctx, reporter);
  constraints.evaluate(in, ctx, reporter);
  tracking.evaluate(in, ctx, reporter);
  actuator.evaluate(in, ctx, reporter);
  stuck.evaluate(in, ctx, reporter);
  health.evaluate(in, ctx, reporter);

  faults.update(reporter, t_s, ctx.mode, in.operator_input.acknowledge, events);
  const Mode before = arbiter.mode();
  arbiter.step(t_s, in.operator_input, faults, events);
  Mode mode = arbiter.mode();

  const double speed_now_mps = std::isfinite(ctx.speed_in_use_mps) && filters[0].initialised()
                                   ? ctx.speed_in_use_mps
                                   : applied.speed_setpoint_mps;
  if (mode == Mode::kSafeStop && before != Mode::kSafeStop) {
    enter_safe_stop(t_s, ctx.estimate_valid, std::abs(speed_now_mps));
  }
  if (mode == Mode::kStopped && before != Mode::kStopped && before != Mode::kSafeStop) {
    // Straight to STOPPED (a stop action): the stop is requested and held at once.
    enter_safe_stop(t_s, ctx.estimate_valid, std::abs(speed_now_mps));
  }
  if (is_tracking(mode) || mode == Mode::kIdle) stop_ramp.end();

  SupervisorOutput& out = output;
  out.commands_clamped = false;
  out.safe_stop_active = false;
  out.speed_valve_closed = false;
  if (mode == Mode::kSafeStop) {
    out.safe_stop = stop_ramp.step(t_s, ctx.speed_in_use_mps, ctx.estimate_valid, pose_finite(in.estimator));
    out.stop_distance_m += std::abs(speed_now_mps) * dt_s;
    if (out.safe_stop.standstill) {
      out.standstill_at_s = t_s;
      arbiter.standstill(t_s, ctx.speed_in_use_mps, config.safe_stop.standstill_mps, events);
      mode = arbiter.mode();
    }
  }
  switch (mode) {
    case Mode::kIdle:
      out.speed_limit_mps = 0.0;
      out.speed_valve_closed = true;
      applied = AppliedCommand{ctx.filtered.tractor_steering_rad, ctx.filtered.trailer_steering_rad, 0.0};
      break;
    case Mode::kCooperative:
    case Mode::kCentralized:
    case Mode::kDecentralized: {
      // The reduced speed is for DECENTRALIZED as a fallback; engaged in it as the nominal
      // mode (scenario `controller: decentralized`) the vehicle runs at the nominal limit.
      const bool fallback = mode == Mode::kDecentralized && arbiter.nominal() != Mode::kDecentralized;
      out.speed_limit_mps = fallback
                                ? std::min(config.decentralized_speed_limit_mps, config.nominal_speed_limit_mps)
                                : config.nominal_speed_limit_mps;
      // A held fault's policy may lower it further (fault_policy.hpp: speed_limit_mps).
      out.speed_limit_mps = std::min(out.speed_limit_mps, faults.speed_limit_mps());
      bool clamped = false;
      out.tractor_steering_cmd_rad = clamp_command(in.commands.tractor_steering_rad,
                                                   config.constraints.command_limit_rad(0),
                                                   last_finite_cmd_tractor_rad, clamped);
      out.trailer_steering_cmd_rad = clamp_command(in.commands.trailer_steering_rad,
                                                   config.constraints.command_limit_rad(1),
                                                   last_finite_cmd_trailer_rad, clamped);
      out.commands_clamped = clamped;
      const double speed_cmd = std::isfinite(in.commands.speed_setpoint_mps) ? in.commands.speed_setpoint_mps : 0.0;
      applied = AppliedCommand{out.tractor_steering_cmd_rad, out.trailer_steering_cmd_rad,
                               std::clamp(speed_cmd, -out.speed_limit_mps, out.speed_limit_mps)};
      break;
    }
    case Mode::kSafeStop:
      out.safe_stop_active = true;
      out.speed_limit_mps = out.safe_stop.speed_setpoint_mps;
      applied.speed_setpoint_mps = out.safe_stop.speed_setpoint_mps;
      stop_steering_pending = true;
      break;
    case Mode::kStopped:
      // Steering held where the last command left it; speed zero, valve closed.
      out.safe_stop_active = true;
      out.speed_valve_closed = true;
      out.speed_limit_mps = 0.0;
      out.safe_stop.held_tractor_steering_rad = applied.tractor_steering_rad;
      out.safe_stop.held_trailer_steering_rad = applied.trailer_steering_rad;
      out.safe_stop.speed_setpoint_mps = 0.0;
      out.safe_stop.standstill = true;
      applied.speed_setpoint_mps = 0.0;
      if (std::isnan(out.standstill_at_s) && !std::isnan(out.stop_requested_at_s)) {
        out.stop_distance_m += std::abs(speed_now_mps) * dt_s;
        if (std::abs(speed_now_mps) < config.safe_stop.standstill_mps) out.standstill_at_s = t_s;
      }
      break;
  }
  mode_changed = mode != before;
  out.mode = mode;
  out.controllers = controller_set_of(mode);
  out.reason = arbiter.reason();
  out.mode_since_s = arbiter.since_s();
  out.estimate_valid = ctx.estimate_valid;
  out.estimated_speed_mps = estimated_speed.update(in.estimator, ctx.estimate_valid, t_s);
  out.hitch_angle_from_estimate = rides_through_stuck("hitch_angle");
  out.speed_from_estimate = rides_through_stuck("speed") && std::isfinite(out.estimated_speed_mps);
  out.active_faults = faults.active();
  out.held_faults = faults.held();
  out.latched_faults = faults.latched();
  out.events_dropped = events.dropped();
  return out;
}

bool Supervisor::State::rides_through_stuck(const char* subject) const noexcept {
  const FaultRecord& r = faults.record(Fault::kSensorStuck);
  if (!r.held) return false;
  bool raised = false;
  for (int k = 0; k < r.raised_count && !raised; ++k) {
    raised = FaultReporter::same_subject(r.raised_subjects[static_cast<std::size_t>(k)], subject);
  }
  return raised && !requests_stop(config.faults[static_cast<std::size_t>(index_of(Fault::kSensorStuck))]
                                      .for_subject(subject)
                                      .worst_action());
}

std::unique_ptr<Supervisor> Supervisor::create(const SupervisorConfig& config, std::string& error) {
  error = config.validate();
  if (!error.empty()) return nullptr;
  return std::unique_ptr<Supervisor>(new Supervisor(std::make_unique<State>(config)));
}

Supervisor::Supervisor(std::unique_ptr<State> state) noexcept : state_(std::move(state)) {}
Supervisor::~Supervisor() = default;

const SupervisorOutput& Supervisor::step(const SupervisorInputs& inputs, double t_s) noexcept {
  return state_->step(inputs, t_s);
}
bool Supervisor::request_restart(int slot, const char* component, const char* cause, double t_s) noexcept {
  State& s = *state_;
  const bool granted = slot >= 0 && slot < kMaxRestartSlots &&
                       s.restarts[static_cast<std::size_t>(slot)].grant(s.config.restart, t_s);
  SupervisorEvent e;
  e.kind = granted ? SupervisorEventKind::kComponentRestart : SupervisorEventKind::kRequestRefused;
  e.t_s = t_s;
  e.from = e.to = s.arbiter.mode();
  e.reason = granted ? cause : "restart_limit";
  e.monitor = "health_monitor";
  e.subject = component;
  e.value = slot >= 0 && slot < kMaxRestartSlots ? s.restarts[static_cast<std::size_t>(slot)].granted() : 0;
  e.threshold = s.config.restart.max_restarts;
  s.events.push(e);
  return granted;
}

bool Supervisor::pop_event(SupervisorEvent& event) noexcept { return state_->events.pop(event); }
std::size_t Supervisor::pending_events() const noexcept { return state_->events.size(); }
Mode Supervisor::mode() const noexcept { return state_->arbiter.mode(); }
const SupervisorConfig& Supervisor::config() const noexcept { return state_->config; }
std::size_t Supervisor::bad_time_count() const noexcept { return state_->bad_time; }

}  // namespace hitch::supervisor
