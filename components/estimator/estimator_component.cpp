#include "components/estimator/estimator_component.hpp"

#include <cstddef>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "components/control_stack/sensor_window.hpp"

namespace hitch::estimator {
namespace {

using vehicle_ports::Signal;

std::size_t at(Signal s) { return static_cast<std::size_t>(s); }

}  // namespace

EstimatorComponent::EstimatorComponent(const vehicle_ports::VehicleSetup& setup)
    : setup_(setup) {
  estimate.skip_in_replay(offsetof(vehicle_ports::EstimateSample, solve_time_s), sizeof(double));
}

rt::ReturnCode EstimatorComponent::on_configure(const YAML::Node&, std::uint64_t) {
  std::string error;
  estimator_ = nmhe::MovingHorizonEstimator::create(setup_.stack.estimator, setup_.stack.nmpc.geometry, error);
  return estimator_ ? rt::ReturnCode::ok : refuse_configuration(error);
}

bool EstimatorComponent::drawbar() const noexcept {
  return setup_.stack.trailer_joints == control_stack::TrailerJoints::kDrawbar;
}

// The measured trailer steering as eq. (1)'s input (control_stack::TrailerJoints).
std::optional<double> EstimatorComponent::trailer_input(std::optional<double> delta_i_rad) const noexcept {
  if (delta_i_rad && drawbar()) return -*delta_i_rad;
  return delta_i_rad;
}

rt::ReturnCode EstimatorComponent::step(const rt::StepContext& context) noexcept {
  step_start_ = std::chrono::steady_clock::now();
  if (!started_) {
    try_start(context.now_ns);
  } else {
    update(context.now_ns);
  }
  return rt::ReturnCode::ok;
}

void EstimatorComponent::try_start(std::int64_t now_ns) noexcept {
  const auto& tractor = tractor_fix.value();
  const auto& trailer = trailer_fix.value();
  const auto& s = sensors.value();
  if (!tractor.has_fix || !trailer.has_fix || !s.valid[at(Signal::kHitchAngle)]) return;
  control_stack::SensorChannels sample;
  sample.hitch_angle_rad = s.latest[at(Signal::kHitchAngle)];
  if (s.valid[at(Signal::kTractorSteering)]) sample.delta_t_rad = s.latest[at(Signal::kTractorSteering)];
  if (s.valid[at(Signal::kTrailerSteering)]) sample.delta_i_rad = s.latest[at(Signal::kTrailerSteering)];
  if (s.valid[at(Signal::kSpeed)]) sample.speed_mps = s.latest[at(Signal::kSpeed)];
  control_stack::SensorWindow screen(setup_.stack.estimator);
  const control_stack::SensorChannels accepted = screen.add(sample);
  if (!accepted.hitch_angle_rad || !std::isfinite(tractor.east_m) || !std::isfinite(tractor.north_m)) return;
  const auto& c = setup_.stack;
  const auto closest = setup_.path->closest(tractor.east_m, tractor.north_m);
  const double tractor_yaw = closest.point.heading_rad;
  // The trailer's yaw in the estimator's sense: its body heading for eq. (1), its track heading
  // chi = tractor yaw - beta + eta delta_i behind a drawbar.
  const double trailer_yaw =
      tractor_yaw - *accepted.hitch_angle_rad + (drawbar() ? c.initial_slip * accepted.delta_i_rad.value_or(0.0) : 0.0);
  nmhe::NmheVector state;
  state << tractor.east_m, tractor.north_m, tractor_yaw, trailer.east_m, trailer.north_m, trailer_yaw, c.initial_slip,
      c.initial_slip, c.initial_slip;
  nmhe::NmheVector std_dev;
  const double g = c.estimator.gps_std_m;
  const double y = c.initial_yaw_std_rad;
  const double sl = c.initial_slip_std;
  std_dev << g, g, y, g, g, y, sl, sl, sl;
  nmhe::MeasurementFrame at_start;
  at_start.tractor_gps = nmhe::PlanarFix{tractor.east_m, tractor.north_m};
  at_start.trailer_gps = nmhe::PlanarFix{trailer.east_m, trailer.north_m};
  at_start.tractor_steering_rad = accepted.delta_t_rad;
  at_start.trailer_steering_rad = trailer_input(accepted.delta_i_rad);
  at_start.hitch_angle_rad = accepted.hitch_angle_rad;
  at_start.speed_mps = accepted.speed_mps;
  time_s_ = 0.0;
  if (!estimator_->initialize(state, std_dev, time_s_, at_start)) return;
  if (estimator_->estimate().status == nmhe::NmheStatus::kInitializing) return;
  started_ = true;
  fixes_seen_ = {tractor.fixes, trailer.fixes};
  window_cursor_ = lowlevel.value().samples;  // the window starts empty at the start
  last_ns_ = now_ns;
  publish(false, false);
}

// The mean of each signal over the screened samples since the previous step, in the order
// they were taken (as control_stack::SensorWindow sums them).
void EstimatorComponent::drain_window(nmhe::MeasurementFrame& frame) noexcept {
  const auto& ll = lowlevel.value();
  std::uint64_t from = window_cursor_;
  if (ll.samples > from + vehicle_ports::kWindowCapacity) from = ll.samples - vehicle_ports::kWindowCapacity;
  std::array<double, vehicle_ports::kSignals> sum{};
  std::array<int, vehicle_ports::kSignals> count{};
  for (std::uint64_t k = from; k < ll.samples; ++k) {
    const auto& e = ll.window[k % vehicle_ports::kWindowCapacity];
    for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
      if (!e.has[s]) continue;
      sum[s] += e.value[s];
      ++count[s];
    }
  }
  window_cursor_ = ll.samples;
  auto mean = [&](Signal s) -> std::optional<double> {
    if (count[at(s)] == 0) return std::nullopt;
    return sum[at(s)] / count[at(s)];
  };
  frame.tractor_steering_rad = mean(Signal::kTractorSteering);
  frame.trailer_steering_rad = trailer_input(mean(Signal::kTrailerSteering));
  frame.hitch_angle_rad = mean(Signal::kHitchAngle);
  frame.speed_mps = mean(Signal::kSpeed);
}

// A reading the supervisor has found stuck and rides through is not fused: the estimator
// would hold its last value (the frozen one) as the model's exogenous beta or v. The hitch
// angle comes from the estimate's own yaws, so eq. (1)'s trailer yaw rate follows the
// estimated pose and the trailer's fixes correct it; the speed from the supervisor's
// estimated_speed_mps (rear-axle displacement along the estimated heading over mu). The
// supervisor still judges the raw reading, so the flag clears when the reading is good again.
void EstimatorComponent::take_flagged_signals(nmhe::MeasurementFrame& frame) const noexcept {
  if (!supervision.connected() || !supervision.has_value()) return;
  const auto& response = supervision.value();
  if (response.hitch_angle_from_estimate) frame.hitch_angle_rad = estimated_hitch_angle_rad(frame);
  if (response.speed_from_estimate && std::isfinite(response.estimated_speed_mps)) {
    frame.speed_mps = response.estimated_speed_mps;
  }
}

// beta from the newest estimate: theta - psi, and behind a drawbar (psi the track heading
// chi = theta - beta + eta delta_i) theta - chi + eta delta_i, with this frame's trailer
// steering where it has one (eq. 1's joint eta u_i + beta is then theta - chi exactly).
double EstimatorComponent::estimated_hitch_angle_rad(const nmhe::MeasurementFrame& frame) const noexcept {
  const auto& e = estimator_->estimate();
  const double yaw_difference = std::remainder(e.state(nmhe::kTractorYaw) - e.state(nmhe::kTrailerYaw),
                                               2.0 * std::numbers::pi);
  if (!drawbar()) return yaw_difference;
  const double u_i = frame.trailer_steering_rad.value_or(e.trailer_steering_rad);
  return yaw_difference - e.state(nmhe::kTrailerSideSlip) * u_i;
}

void EstimatorComponent::update(std::int64_t now_ns) noexcept {
  const vehicle_ports::GpsFixSample* fixes[2] = {&tractor_fix.value(), &trailer_fix.value()};
  nmhe::MeasurementFrame frame;
  std::array<bool, 2> offered{};
  for (std::size_t b = 0; b < 2; ++b) {
    if (fixes[b]->fixes == fixes_seen_[b]) continue;
    fixes_seen_[b] = fixes[b]->fixes;
    offered[b] = true;
    (b == 0 ? frame.tractor_gps : frame.trailer_gps) =
        nmhe::PlanarFix{fixes[b]->east_m, fixes[b]->north_m, fixes[b]->sigma_m};
  }
  drain_window(frame);
  take_flagged_signals(frame);
  // A non-finite or non-positive interval gives a time the NMHE rejects (kRejectedFrame); the
  // estimator's clock only moves with accepted frames.
  const double time_s = time_s_ + static_cast<double>(now_ns - last_ns_) * 1e-9;
  last_ns_ = now_ns;
  const auto& e = estimator_->update(frame, time_s);
  if (e.status != nmhe::NmheStatus::kRejectedFrame) time_s_ = time_s;
  // The antenna whose fix was offered and whose accepted-fix age did not restart is the one
  // that jumped.
  const double age_s[2] = {e.tractor_fix_age_s, e.trailer_fix_age_s};
  std::array<bool, 2> jumped{};
  for (std::size_t b = 0; b < 2; ++b) jumped[b] = e.gps_outlier_rejected && offered[b] && !(age_s[b] < 1e-9);
  publish(jumped[0], jumped[1]);
}

void EstimatorComponent::publish(bool jump_tractor, bool jump_trailer) noexcept {
  const auto& e = estimator_->estimate();
  sample_.started = true;
  ++sample_.updates;
  sample_.status = static_cast<supervisor::EstimatorStatus>(e.status);
  for (int i = 0; i < 9; ++i) {
    sample_.state[static_cast<std::size_t>(i)] = e.state(i);
    sample_.std_dev[static_cast<std::size_t>(i)] = e.std_dev(i);
  }
  sample_.tractor_position_drms_m = e.tractor_position_drms_m;
  sample_.trailer_position_drms_m = e.trailer_position_drms_m;
  sample_.tractor_fix_age_s = e.tractor_fix_age_s;
  sample_.trailer_fix_age_s = e.trailer_fix_age_s;
  sample_.dead_reckoning = e.dead_reckoning;
  sample_.gps_outlier_rejected = e.gps_outlier_rejected;
  sample_.jump_rejected = {jump_tractor, jump_trailer};
  sample_.rejected_total = e.rejected_total.total();
  sample_.prior_resets = e.prior_resets;
  // Wall-clock time of the update: statistics only, nothing downstream depends on it.
  sample_.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start_).count();
  estimate.write(sample_);
}

}  // namespace hitch::estimator
