#include "components/reference/reference_component.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hitch::reference {
namespace {

double wrap_angle(double a) noexcept { return std::remainder(a, 2.0 * std::numbers::pi); }

ReferenceConfig reference_config(const control_stack::ControlStackConfig& c) {
  ReferenceConfig r;
  r.mode = c.reference_mode;
  r.tractor_wheelbase_m = c.nmpc.geometry.tractor_wheelbase_m;
  r.node_dt_s = c.nmpc.interval_s;
  r.horizon = c.nmpc.intervals;
  return r;
}

}  // namespace

ReferenceComponent::ReferenceComponent(const vehicle_ports::VehicleSetup& setup)
    : setup_(setup),
      tractor_points_(static_cast<std::size_t>(setup.stack.nmpc.intervals) + 1),
      trailer_points_(static_cast<std::size_t>(setup.stack.nmpc.intervals) + 1) {}

rt::ReturnCode ReferenceComponent::on_configure(const YAML::Node&, std::uint64_t) {
  if (setup_.path == nullptr) return refuse_configuration("reference: the setup has no path");
  if (setup_.stack.nmpc.intervals + 1 > vehicle_ports::kMaxNodes) {
    return refuse_configuration("reference: horizon exceeds the nodes a sample carries");
  }
  std::string error;
  reference_ = TrackingReference::create(*setup_.path, reference_config(setup_.stack), error);
  return reference_ ? rt::ReturnCode::ok : refuse_configuration(error);
}

rt::ReturnCode ReferenceComponent::step(const rt::StepContext&) noexcept {
  const auto& e = estimate.value();
  if (!e.started) return rt::ReturnCode::ok;
  bool finite = e.status != supervisor::EstimatorStatus::kInitializing;
  for (const double v : e.state) finite = finite && std::isfinite(v);
  if (finite) {
    if (!have_view_) reference_->reset();
    view_ = e.state;
    have_view_ = true;
  }
  if (!have_view_) return rt::ReturnCode::ok;
  const auto& x = view_;
  const double mu = x[6];
  TrackedPoses poses;
  poses.tractor = {x[0], x[1]};
  poses.tractor_heading_rad = x[2];
  poses.trailer = {x[3], x[4]};
  const double planning_speed_mps = std::max(lowlevel.value().filtered_speed_mps, setup_.stack.min_planning_speed_mps);
  const auto status = reference_->update(poses, mu * planning_speed_mps, tractor_points_, trailer_points_);
  ++sample_.sample;
  sample_.status = static_cast<std::uint8_t>(status);
  sample_.valid = status == ReferenceStatus::kOk;
  sample_.nodes = static_cast<int>(tractor_points_.size());
  for (std::size_t k = 0; k < tractor_points_.size(); ++k) {
    const auto& t = tractor_points_[k];
    const auto& i = trailer_points_[k];
    auto& n = sample_.node[k];
    n.tractor_x_m = t.x_m;
    n.tractor_y_m = t.y_m;
    // Path headings unwrapped next to the estimate, so the (tiny) yaw weight never sees 2 pi.
    n.tractor_yaw_rad = x[2] + wrap_angle(t.heading_rad - x[2]);
    n.trailer_x_m = i.x_m;
    n.trailer_y_m = i.y_m;
    n.trailer_yaw_rad = x[5] + wrap_angle(i.heading_rad - x[5]);
  }
  sample_.speed_mps = planning_speed_mps;
  sample_.hitch_angle_rad = x[2] - x[5];
  sample_.mu = mu;
  sample_.kappa = x[7];
  sample_.eta = x[8];
  for (std::size_t i = 0; i < 6; ++i) sample_.x0[i] = x[i];
  sample_.measured_tractor_steering_rad = lowlevel.value().measured_tractor_steering_rad;
  sample_.measured_trailer_steering_rad = lowlevel.value().measured_trailer_steering_rad;
  if (status == ReferenceStatus::kOk) sample_.tractor_progress_m = reference_->tractor_closest().point.s_m;
  nodes.write(sample_);
  return rt::ReturnCode::ok;
}

}  // namespace hitch::reference
