#include "supervisor/monitors/input_monitor.hpp"

#include <cmath>

namespace hitch::supervisor {
namespace {

class Checker {
 public:
  explicit Checker(FaultReporter& out) noexcept : out_(out) {}
  void finite(double value, const char* name) noexcept {
    if (!std::isfinite(value)) out_.report(Fault::kNonFiniteInput, name, value, 0.0);
  }
  void not_nan(double value, const char* name) noexcept {
    if (std::isnan(value)) out_.report(Fault::kNonFiniteInput, name, value, 0.0);
  }

 private:
  FaultReporter& out_;
};

}  // namespace

void InputMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) const noexcept {
  Checker check(out);
  check.finite(in.measured.speed_mps, "speed");
  check.finite(in.measured.hitch_angle_rad, "hitch_angle");
  check.finite(in.measured.tractor_steering_rad, "tractor_steering");
  check.finite(in.measured.trailer_steering_rad, "trailer_steering");
  if (is_tracking(ctx.mode)) {
    // Commands and tracking errors are only produced while a tracking controller runs.
    check.finite(in.commands.tractor_steering_rad, "cmd_tractor_steering");
    check.finite(in.commands.trailer_steering_rad, "cmd_trailer_steering");
    check.finite(in.commands.speed_setpoint_mps, "cmd_speed");
    check.finite(in.tracking_error_m[0], "tracking_error_tractor");
    check.finite(in.tracking_error_m[1], "tracking_error_trailer");
  }
  check.not_nan(in.gps[0].fix_age_s, "gps_tractor_fix_age");
  check.not_nan(in.gps[1].fix_age_s, "gps_trailer_fix_age");
  const EstimatorInput& est = in.estimator;
  if (est.present && est.status != EstimatorStatus::kInitializing) {
    check.finite(est.tractor_x_m, "est_x_t");
    check.finite(est.tractor_y_m, "est_y_t");
    check.finite(est.tractor_yaw_rad, "est_theta");
    check.finite(est.trailer_x_m, "est_x_i");
    check.finite(est.trailer_y_m, "est_y_i");
    check.finite(est.trailer_yaw_rad, "est_psi");
    check.not_nan(est.tractor_position_drms_m, "est_drms_t");
    check.not_nan(est.trailer_position_drms_m, "est_drms_i");
  }
  for (const SolverInput& solver : in.solvers) {
    if (solver.present) check.not_nan(solver.solve_time_s, "solve_time");
  }
  for (int i = 0; i < components_; ++i) {
    const ComponentHealthInput& c = in.components[static_cast<std::size_t>(i)];
    if (c.present) check.not_nan(c.newest_input_age_s, "component_input_age");
  }
  for (int i = 0; i < messages_; ++i) {
    const CanMessageInput& m = in.can.messages[static_cast<std::size_t>(i)];
    if (m.present) check.not_nan(m.age_s, "can_message_age");
  }
}

}  // namespace hitch::supervisor
