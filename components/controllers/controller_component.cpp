#include "components/controllers/controller_component.hpp"

#include <cstddef>

namespace hitch::controllers {

ControllerComponent::ControllerComponent(const vehicle_ports::VehicleSetup& setup, supervisor::ControllerSet runs,
                                         std::uint8_t bodies)
    : setup_(setup), runs_(runs) {
  sample_.bodies = bodies;
}

rt::ReturnCode ControllerComponent::on_configure(const YAML::Node&, std::uint64_t) {
  std::string error;
  if (create_controller(error) != rt::ReturnCode::ok) return refuse_configuration(error);
  if (horizon() + 1 > vehicle_ports::kMaxNodes) return rt::ReturnCode::error;
  references.set_fallback(&ControllerComponent::shift);
  references.skip_in_replay(offsetof(vehicle_ports::ReferencesSample, solve_time_s), sizeof(double));
  return rt::ReturnCode::ok;
}

// The runtime's fallback for a result that came too late: what the previous plan intended
// for this sample (its inputs at node 1). The solve count stays: no new solve was judged.
void ControllerComponent::shift(vehicle_ports::ReferencesSample& sample) noexcept {
  sample.tractor_rad = sample.shifted_tractor_rad;
  sample.trailer_rad = sample.shifted_trailer_rad;
}

rt::ReturnCode ControllerComponent::step(const rt::StepContext& context) noexcept {
  const auto& n = nodes.value();
  const bool active = mode.has_value() && mode.value().controllers == runs_;
  sample_.active = active;
  ++sample_.samples;
  if (!active || !n.valid || n.nodes != horizon() + 1) {
    was_active_ = false;
    references.write(sample_);
    return rt::ReturnCode::ok;
  }
  nmpc::NodeSignals signals;
  signals.speed_mps = n.speed_mps;
  signals.hitch_angle_rad = n.hitch_angle_rad;
  signals.longitudinal_slip = n.mu;
  signals.tractor_side_slip = n.kappa;
  signals.trailer_side_slip = n.eta;
  for (int k = 0; k <= horizon(); ++k) {
    const auto& node = n.node[static_cast<std::size_t>(k)];
    nmpc::NodeReference r;
    r.tractor_x_m = node.tractor_x_m;
    r.tractor_y_m = node.tractor_y_m;
    r.tractor_yaw_rad = node.tractor_yaw_rad;
    r.trailer_x_m = node.trailer_x_m;
    r.trailer_y_m = node.trailer_y_m;
    r.trailer_yaw_rad = node.trailer_yaw_rad;
    set_node(k, r, signals);
  }
  State x0;
  for (int i = 0; i < 6; ++i) x0(i) = n.x0[static_cast<std::size_t>(i)];
  set_measured_steering({n.measured_tractor_steering_rad, n.measured_trailer_steering_rad});
  if (!was_active_) {
    reset(x0, context.now_ns);
    was_active_ = true;
  }
  const auto start = std::chrono::steady_clock::now();
  vehicle_ports::ReferencesSample shifted = sample_;
  sample_.status = solve(x0, sample_, shifted);
  sample_.shifted_tractor_rad = shifted.tractor_rad;
  sample_.shifted_trailer_rad = shifted.trailer_rad;
  // Wall-clock solve time: statistics only, nothing downstream depends on it.
  sample_.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++sample_.solves;
  references.write(sample_);
  return rt::ReturnCode::ok;
}

}  // namespace hitch::controllers
