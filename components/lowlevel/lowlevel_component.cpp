#include "components/lowlevel/lowlevel_component.hpp"

#include <cmath>

namespace hitch::lowlevel {
namespace {

using vehicle_ports::kNaN;

}  // namespace

LowlevelComponent::LowlevelComponent(const vehicle_ports::VehicleSetup& setup)
    : setup_(setup), screen_(setup.stack.estimator) {}

rt::ReturnCode LowlevelComponent::on_configure(const YAML::Node&, std::uint64_t) {
  const auto& stack = setup_.stack;
  std::string error;
  tractor_loop_ = SteeringLoop::create(
      control_stack::default_steering_loop(stack.nmpc.tractor_steer_limit_rad, stack.lowlevel_sample_s),
      error);
  if (!tractor_loop_) return refuse_configuration(error);
  trailer_loop_ = SteeringLoop::create(
      control_stack::default_steering_loop(stack.nmpc.trailer_steer_limit_rad, stack.lowlevel_sample_s),
      error);
  if (!trailer_loop_) return refuse_configuration(error);
  speed_cascade_ = SpeedCascade::create(
      stack.speed_cascade.value_or(control_stack::default_speed_cascade(stack.lowlevel_sample_s)), error);
  if (!speed_cascade_) return refuse_configuration(error);
  return rt::ReturnCode::ok;
}

rt::ReturnCode LowlevelComponent::step(const rt::StepContext&) noexcept {
  const auto& in = sensors.value();
  control_stack::SensorChannels channels;
  std::optional<double>* slots[vehicle_ports::kSignals] = {&channels.delta_t_rad, &channels.delta_i_rad,
                                                           &channels.hitch_angle_rad, &channels.speed_mps};
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    if (in.fresh[s]) *slots[s] = in.value[s];
  }
  if (supervision.connected() && supervision.has_value()) {
    const auto& response = supervision.value();
    if (response.hitch_angle_from_estimate) channels.hitch_angle_rad.reset();
    if (response.speed_from_estimate && channels.speed_mps) channels.speed_mps = response.estimated_speed_mps;
  }
  const control_stack::SensorChannels accepted = screen_.add(channels);
  screen_.clear();  // only its screening and counts are used here; the estimator averages
  const std::optional<double>* kept[vehicle_ports::kSignals] = {&accepted.delta_t_rad, &accepted.delta_i_rad,
                                                                &accepted.hitch_angle_rad, &accepted.speed_mps};
  auto& entry = sample_.window[sample_.samples % vehicle_ports::kWindowCapacity];
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    entry.has[s] = kept[s]->has_value();
    entry.value[s] = kept[s]->value_or(0.0);
  }
  ++sample_.samples;
  if (accepted.delta_t_rad) sample_.measured_tractor_steering_rad = *accepted.delta_t_rad;
  if (accepted.delta_i_rad) sample_.measured_trailer_steering_rad = *accepted.delta_i_rad;
  if (accepted.speed_mps) {
    if (!sample_.has_speed) {
      sample_.filtered_speed_mps = *accepted.speed_mps;
      sample_.has_speed = true;
    } else {
      const double a = 1.0 - std::exp(-setup_.stack.lowlevel_sample_s / setup_.stack.speed_filter_s);
      sample_.filtered_speed_mps += a * (*accepted.speed_mps - sample_.filtered_speed_mps);
    }
  }
  // Until the supervisor's first command the loops hold the measured steering.
  const auto& c = command.value();
  const bool commanded = command.has_value() && c.references_valid;
  const double tractor_ref = commanded ? c.reference_tractor_rad : sample_.measured_tractor_steering_rad;
  const double trailer_ref = commanded ? c.reference_trailer_rad : sample_.measured_trailer_steering_rad;
  // A missing or rejected measurement reaches each loop as NaN: the loop holds its command.
  sample_.tractor_steering_cmd_rad = tractor_loop_->step(tractor_ref, accepted.delta_t_rad.value_or(kNaN)).command;
  sample_.trailer_steering_cmd_rad = trailer_loop_->step(trailer_ref, accepted.delta_i_rad.value_or(kNaN)).command;
  const auto speed = speed_cascade_->step(c.speed_setpoint_mps, accepted.speed_mps.value_or(kNaN), kNaN);
  sample_.valve_voltage_v = speed.valve_voltage_v;
  const auto& health = screen_.health();
  for (std::size_t s = 0; s < vehicle_ports::kSignals; ++s) {
    sample_.rejected[s] = health.rejected_by_channel[s];
    sample_.missing[s] = health.missing_by_channel[s];
  }
  state.write(sample_);
  return rt::ReturnCode::ok;
}

}  // namespace hitch::lowlevel
