#include "components/safe_stop/safe_stop_component.hpp"

#include <cmath>

namespace hitch::safe_stop {

rt::ReturnCode SafeStopComponent::on_configure(const YAML::Node&, std::uint64_t) {
  if (setup_.path == nullptr) return rt::ReturnCode::error;
  controller_ = std::make_unique<SafeStopController>(setup_.supervisor.safe_stop, setup_.supervisor.constraints,
                                                     setup_.path);
  pose_ = {};
  stopping_ = false;
  steering_ = {};
  return rt::ReturnCode::ok;
}

rt::ReturnCode SafeStopComponent::step(const rt::StepContext&) noexcept {
  const auto& e = estimate.value();
  if (e.started) pose_ = {e.state[0], e.state[1], e.state[2]};
  vehicle_ports::ActuatorCommandSample c = command_in.value();
  const supervisor::SupervisorOutput& s = supervision.value();
  const bool safe_stop = supervision.has_value() && s.mode == supervisor::Mode::kSafeStop;
  const bool stopped = supervision.has_value() && s.mode == supervisor::Mode::kStopped;
  steering_.present = safe_stop;
  if (safe_stop) {
    if (!stopping_) controller_->begin(s.safe_stop.emergency, pose_);
    stopping_ = true;
    const SafeStopSteering st = controller_->step(s.safe_stop.emergency, pose_);
    steering_.tractor_steering_rad = st.tractor_steering_rad;
    steering_.trailer_steering_rad = st.trailer_steering_rad;
  } else {
    stopping_ = false;
  }
  if (safe_stop || stopped) {
    const double tractor_rad = safe_stop ? steering_.tractor_steering_rad : s.safe_stop.held_tractor_steering_rad;
    const double trailer_rad = safe_stop ? steering_.trailer_steering_rad : s.safe_stop.held_trailer_steering_rad;
    if (std::isfinite(tractor_rad) && std::isfinite(trailer_rad)) {
      c.tractor_steer_rad = c.reference_tractor_rad = tractor_rad;
      c.trailer_steer_rad = c.reference_trailer_rad = trailer_rad;
      c.status = ocp::SolveStatus::kSuccess;
      c.references_valid = true;
    } else {
      c.status = ocp::SolveStatus::kNonFiniteInput;  // the supervisor's references as they are
    }
  }
  command.write(c);
  steering.write(steering_);
  return rt::ReturnCode::ok;
}

}  // namespace hitch::safe_stop
