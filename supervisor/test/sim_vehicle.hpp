#pragma once
// A small closed loop for the supervisor's tests, in simulated time at the low-level rate:
// the paper's kinematic tractor-trailer (eq. 1 without slip, beta = theta - psi as in the HIL
// plant), steering actuators with the HIL plant's rate limit, a first-order speed response,
// sensors with the HIL's noise and 1-degree resolution, GPS at 20 Hz, an estimate at 5 Hz,
// solvers at 5 Hz, and a tracking "controller" that holds the straight path y = 0. Tests then
// break one piece (a stuck actuator, a silent GPS) and watch the supervisor. The hitch-angle
// sensor reads theta - psi (HitchGeometry::kPaperModel, the supervisor told so), or with
// kDrawbar the drawbar sensor's theta - psi + delta_i, psi then being the trailer's track
// heading (eta = 1).
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "supervisor/supervisor.hpp"

namespace hitch::supervisor::test {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Plant {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0, psi_rad = 0.0;
  double speed_mps = 0.0;
  double delta_t_rad = 0.0, delta_i_rad = 0.0;
  double beta_rad() const { return theta_rad - psi_rad; }
};

class SimVehicle {
 public:
  static constexpr double kDt = 0.01;          // low level, 100 Hz
  static constexpr double kControlPeriod = 0.2;  // 5 Hz
  static constexpr double kGpsPeriod = 0.05;     // 20 Hz

  explicit SimVehicle(const SupervisorConfig& config, double initial_speed_mps = 1.0, unsigned seed = 1,
                      HitchGeometry hitch_sensor = HitchGeometry::kPaperModel)
      : hitch_sensor_(hitch_sensor), noise_(seed) {
    std::string error;
    SupervisorConfig told = config;
    told.stuck_sensor.hitch_geometry = hitch_sensor;
    supervisor_ = Supervisor::create(told, error);
    plant.speed_mps = initial_speed_mps;
    for (auto& gps : inputs.gps) gps.quality = contracts::FixQuality::kRtkFixed;
    for (auto& solver : inputs.solvers) solver.present = false;
    inputs.solvers[0].present = true;
    inputs.solvers[1].present = true;
    inputs.can.present = true;
    for (std::size_t i = 0; i < config.health.components.size(); ++i) inputs.components[i].present = true;
    for (std::size_t i = 0; i < config.can.messages.size(); ++i) inputs.can.messages[i].present = true;
    component_count_ = config.health.components.size();
    message_count_ = config.can.messages.size();
  }

  // Sensors and health as a healthy system produces them, then `fault` edits them.
  std::function<void(SupervisorInputs&, double t_s)> fault;
  // Plant-side faults: a stuck actuator holds its angle.
  bool tractor_actuator_stuck = false;
  bool trailer_actuator_stuck = false;
  double speed_setpoint_mps = 1.0;  // what the tracking controller asks for
  double tractor_steer_cmd_rad = 0.0;  // added to the path-holding steering
  bool angle_noise = true;
  bool ignore_speed_limit = false;  // a runaway speed loop
  double mu = 1.0;                  // longitudinal slip of eq. (1): ground speed mu v
  std::array<bool, kBodies> gps_silent{false, false};  // no new fixes (a dropout)

  const SupervisorOutput& step() {
    t_s += kDt;
    advance_plant();
    sense();
    if (fault) fault(inputs, t_s);
    output = supervisor_->step(inputs, t_s);
    SupervisorEvent e;
    while (supervisor_->pop_event(e)) events.push_back(e);
    inputs.operator_input = OperatorInput{};
    return output;
  }
  // Steps until `until` holds or duration_s has passed; returns the time it held (or -1).
  double run(double duration_s, const std::function<bool(const SupervisorOutput&)>& until = {}) {
    const double end_s = t_s + duration_s;
    while (t_s < end_s - 1e-9) {
      step();
      if (until && until(output)) return t_s;
    }
    return -1.0;
  }
  void engage() {
    inputs.operator_input.engage = true;
    step();
  }

  const SupervisorEvent* first_event(SupervisorEventKind kind, Fault fault_kind) const {
    for (const auto& e : events) {
      if (e.kind == kind && e.has_fault && e.fault == fault_kind) return &e;
    }
    return nullptr;
  }
  const SupervisorEvent* first_mode_change(Mode to) const {
    for (const auto& e : events) {
      if (e.kind == SupervisorEventKind::kModeChange && e.to == to) return &e;
    }
    return nullptr;
  }

  Plant plant;
  SupervisorInputs inputs;
  SupervisorOutput output;
  std::vector<SupervisorEvent> events;
  double t_s = 0.0;
  Supervisor& supervisor() { return *supervisor_; }

 private:
  void advance_plant() {
    // Commands in force: the tracking controller's in tracking modes, the supervisor's otherwise.
    double cmd_t = 0.0, cmd_i = 0.0, cmd_v = 0.0;
    if (is_tracking(output.mode)) {
      cmd_t = output.tractor_steering_cmd_rad;
      cmd_i = output.trailer_steering_cmd_rad;
      cmd_v = ignore_speed_limit ? speed_setpoint_mps : std::min(speed_setpoint_mps, output.speed_limit_mps);
    } else if (output.safe_stop_active) {
      // The safe-stop controller (components/safe_stop) steers straight here: the path is y = 0
      // and an emergency stop steers straight anyway; STOPPED holds the steering.
      cmd_t = output.mode == Mode::kStopped ? output.safe_stop.held_tractor_steering_rad : 0.0;
      cmd_i = output.mode == Mode::kStopped ? output.safe_stop.held_trailer_steering_rad : 0.0;
      cmd_v = output.safe_stop.speed_setpoint_mps;
    } else {
      cmd_v = plant.speed_mps;  // IDLE: the vehicle is driven by hand at its speed
    }
    const double max_step = 40.0 * kDeg * kDt;
    const auto actuate = [max_step](double& angle, double command) {
      const double lagged = angle + (command - angle) * kDt / (0.1 + kDt);
      angle += std::clamp(lagged - angle, -max_step, max_step);
    };
    if (!tractor_actuator_stuck) actuate(plant.delta_t_rad, cmd_t);
    if (!trailer_actuator_stuck) actuate(plant.delta_i_rad, cmd_i);
    if (output.speed_valve_closed && output.mode != Mode::kIdle) cmd_v = 0.0;
    const double dv = (cmd_v - plant.speed_mps) * kDt / 0.3;
    plant.speed_mps += std::clamp(dv, -2.0 * kDt, 2.0 * kDt);
    // Paper eq. (1) with mu = kappa = eta = 1.
    const double v = plant.speed_mps;
    const double beta = plant.beta_rad();
    plant.x_m += mu * v * std::cos(plant.theta_rad) * kDt;
    plant.y_m += mu * v * std::sin(plant.theta_rad) * kDt;
    plant.theta_rad += mu * v * std::tan(plant.delta_t_rad) / 1.4 * kDt;
    plant.psi_rad += mu * v / 1.3 * (std::sin(plant.delta_i_rad + beta) -
                                1.1 / 1.4 * std::tan(plant.delta_t_rad) * std::cos(plant.delta_i_rad + beta)) * kDt;
    ++ticks_;
  }

  double hitch_reading_rad() const {
    return hitch_sensor_ == HitchGeometry::kDrawbar ? plant.beta_rad() + plant.delta_i_rad : plant.beta_rad();
  }

  double angle_sensor(double truth) {
    const double noisy = angle_noise ? truth + angle_noise_dist_(noise_) : truth;
    return std::round(noisy / kDeg) * kDeg;  // 1-degree resolution
  }

  void sense() {
    SupervisorInputs& in = inputs;
    in.measured.speed_mps = plant.speed_mps + (angle_noise ? speed_noise_dist_(noise_) : 0.0);
    in.measured.hitch_angle_rad = angle_sensor(hitch_reading_rad());
    in.measured.tractor_steering_rad = angle_sensor(plant.delta_t_rad);
    in.measured.trailer_steering_rad = angle_sensor(plant.delta_i_rad);
    const bool gps_tick = ticks_ % 5 == 0;
    const bool control_tick = ticks_ % 20 == 0;
    for (std::size_t a = 0; a < in.gps.size(); ++a) {
      GpsInput& gps = in.gps[a];
      if (gps_tick && !gps_silent[a]) {
        gps.has_fix = true;
        gps.fix_age_s = 0.0;
        gps.quality = contracts::FixQuality::kRtkFixed;
      } else {
        gps.fix_age_s += kDt;
      }
      gps.jump_rejected = false;
    }
    if (control_tick) {
      EstimatorInput& est = in.estimator;
      est.present = true;
      est.status = EstimatorStatus::kOk;
      ++est.heartbeat;
      est.tractor_position_drms_m = 0.03;
      est.trailer_position_drms_m = 0.03;
      est.dead_reckoning = false;
      // The estimate's errors as the project measured them (docs/results.md: yaw RMS about
      // 0.23 deg per body) plus 2 cm of position noise.
      est.tractor_x_m = plant.x_m + position_noise_(noise_);
      est.tractor_y_m = plant.y_m + position_noise_(noise_);
      est.tractor_yaw_rad = plant.theta_rad + yaw_noise_(noise_);
      est.trailer_x_m = plant.x_m - 2.0 * std::cos(plant.psi_rad) + position_noise_(noise_);
      est.trailer_y_m = plant.y_m - 2.0 * std::sin(plant.psi_rad) + position_noise_(noise_);
      est.trailer_yaw_rad = plant.psi_rad + yaw_noise_(noise_);
      for (auto& solver : in.solvers) {
        if (!solver.present) continue;
        ++solver.heartbeat;
        solver.status = contracts::SolveStatus::kSuccess;
        solver.overrun = false;
        solver.solve_time_s = 0.007;
      }
      // The tracking controller: hold y = 0, heading 0 (a proportional law is enough here).
      const double steer = std::clamp(-0.5 * plant.y_m - 1.0 * plant.theta_rad, -0.6, 0.6);
      in.commands.tractor_steering_rad = steer + tractor_steer_cmd_rad;
      in.commands.trailer_steering_rad = 0.0;
      in.commands.speed_setpoint_mps = speed_setpoint_mps;
      in.tracking_error_m[0] = std::abs(plant.y_m);
      in.tracking_error_m[1] = std::abs(est.trailer_y_m);
    }
    for (std::size_t i = 0; i < component_count_; ++i) {
      ComponentHealthInput& c = in.components[i];
      if (control_tick) ++c.health.steps;
      c.health.state = rt::LifecycleState::active;
      c.newest_input_age_s = 0.01;
    }
    in.can.bus_off = false;
    in.can.bus_off_recovering = false;
    in.can.bus_off_gave_up = false;
    in.can.bus_off_restarts = 0;
    for (std::size_t i = 0; i < message_count_; ++i) in.can.messages[i].age_s = 0.01;
  }

  HitchGeometry hitch_sensor_;
  std::unique_ptr<Supervisor> supervisor_;
  std::mt19937 noise_;
  std::normal_distribution<double> angle_noise_dist_{0.0, 0.0175};
  std::normal_distribution<double> speed_noise_dist_{0.0, 0.1};
  std::normal_distribution<double> position_noise_{0.0, 0.02};
  std::normal_distribution<double> yaw_noise_{0.0, 0.004};
  std::uint64_t ticks_ = 0;
  std::size_t component_count_ = 0;
  std::size_t message_count_ = 0;
};

}  // namespace hitch::supervisor::test
