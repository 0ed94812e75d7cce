#include "hil/pxi/can_sensor_nodes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hitch::hil::pxi {
namespace {

void drain(can::CanTransport* transport) noexcept {
  can::CanReceived received;
  for (int n = 0; n < 256; ++n) {
    const auto status = transport->receive(received);
    if (status == can::CanIoStatus::kWouldBlock || status == can::CanIoStatus::kClosed ||
        status == can::CanIoStatus::kIoError) {
      return;
    }
  }
}

}  // namespace

std::string CanSensorNodes::configure(const can_bus::CanDatabase& database, const SensorNodeTransports& transports,
                                      const SensorNodesConfig& config) {
  if (transports.tractor_steer == nullptr || transports.trailer_steer == nullptr || transports.hitch_sensor == nullptr ||
      transports.wheel_encoders == nullptr) {
    return "every sensor node needs a transport";
  }
  if (config.encoder_window_frames < 1 || config.encoder_window_frames > kMaxEncoderWindow) {
    return "encoder_window_frames must be 1..16";
  }
  const char* steering_names[2] = {"TractorSteerFb", "TrailerSteerFb"};
  for (std::size_t i = 0; i < 2; ++i) {
    if (auto e = steering_[i].configure(database, steering_names[i]); !e.empty()) return e;
    steer_angle_[i] = steering_[i].signal("SteerAngle");
    steer_rate_[i] = steering_[i].signal("SteerRate");
    steer_state_[i] = steering_[i].signal("ActuatorState");
    if (steer_angle_[i] < 0 || steer_rate_[i] < 0 || steer_state_[i] < 0) return std::string(steering_names[i]) + " lacks its signals";
  }
  for (auto [sender, name] : {std::pair{&hitch_, "HitchAngle"}, std::pair{&encoders_, "WheelEncoders"},
                              std::pair{&hitch_heartbeat_, "HeartbeatHitchSensor"},
                              std::pair{&encoder_heartbeat_, "HeartbeatWheelEnc"}}) {
    if (auto e = sender->configure(database, name); !e.empty()) return e;
  }
  hitch_angle_ = hitch_.signal("HitchAngle");
  hitch_state_ = hitch_.signal("SensorState");
  left_ = encoders_.signal("LeftWheelSpeed");
  right_ = encoders_.signal("RightWheelSpeed");
  vehicle_ = encoders_.signal("VehicleSpeed");
  encoder_state_ = encoders_.signal("EncoderState");
  hitch_node_state_ = hitch_heartbeat_.signal("NodeState");
  encoder_node_state_ = encoder_heartbeat_.signal("NodeState");
  if (hitch_angle_ < 0 || hitch_state_ < 0 || left_ < 0 || right_ < 0 || vehicle_ < 0 || encoder_state_ < 0 ||
      hitch_node_state_ < 0 || encoder_node_state_ < 0) {
    return "HitchAngle, WheelEncoders or a heartbeat lacks its signals";
  }
  config_ = config;
  transports_ = transports;
  noise_ = NormalSampler(config.seed);
  faults_ = {};
  last_sent_ = {};
  encoder_samples_ = 0;
  return {};
}

void CanSensorNodes::set_fault(SensorChannel channel, const SensorFault& fault) noexcept {
  faults_[index(channel)] = fault;
}

double CanSensorNodes::stuck_reading(SensorChannel channel) const noexcept {
  return faults_[index(channel)].stuck ? last_sent_[index(channel)] : std::numeric_limits<double>::quiet_NaN();
}

double CanSensorNodes::measured(SensorChannel channel, double truth, double resolution) noexcept {
  const SensorFault& f = faults_[index(channel)];
  // One draw per frame whatever the faults, so a fault does not shift the noise of later frames.
  const double base_noise = channel == SensorChannel::kSpeed ? 0.0 : noise_.normal(config_.angle_noise_sigma_rad);
  const double extra = noise_.normal(f.extra_sigma);
  double value = truth + base_noise + extra;
  if (resolution > 0.0) value = std::round(value / resolution) * resolution;
  if (f.stuck) return last_sent_[index(channel)];
  last_sent_[index(channel)] = value;
  return value;
}

void CanSensorNodes::send_steering(std::size_t axis, std::int64_t now_ns, double angle, double rate,
                                   ActuatorState state) noexcept {
  auto& sender = steering_[axis];
  if (!sender.due(now_ns)) return;
  const auto channel = axis == 0 ? SensorChannel::kTractorSteering : SensorChannel::kTrailerSteering;
  const SensorFault& f = faults_[index(channel)];
  sender.set(steer_angle_[axis], measured(channel, angle, config_.angle_resolution_rad));
  sender.set(steer_rate_[axis], rate);
  sender.set(steer_state_[axis], f.invalid ? static_cast<double>(ActuatorState::kFault) : static_cast<double>(state));
  can::CanTransport* t = axis == 0 ? transports_.tractor_steer : transports_.trailer_steer;
  if (f.silent) {
    sender.skip_if_due(now_ns);
  } else {
    sender.send_if_due(*t, now_ns);
  }
}

void CanSensorNodes::send_encoders(std::int64_t now_ns, const TractorTrailerPlant& plant) noexcept {
  if (!encoders_.due(now_ns)) return;
  // Ticks at each frame; the speed is the tick difference over the window, as the ECU computes it.
  for (int i = kMaxEncoderWindow; i > 0; --i) {
    left_ticks_[static_cast<std::size_t>(i)] = left_ticks_[static_cast<std::size_t>(i - 1)];
    right_ticks_[static_cast<std::size_t>(i)] = right_ticks_[static_cast<std::size_t>(i - 1)];
  }
  left_ticks_[0] = plant.left_encoder_ticks();
  right_ticks_[0] = plant.right_encoder_ticks();
  if (encoder_samples_ <= kMaxEncoderWindow) ++encoder_samples_;
  const int window = std::min(config_.encoder_window_frames, encoder_samples_ - 1);
  const auto& s = plant.config().sensors;
  const double tick_m = 2.0 * std::numbers::pi * s.wheel_radius_m / s.encoder_ticks_per_rev;
  double left = 0.0;
  double right = 0.0;
  if (window > 0) {
    const double span_s = static_cast<double>(window) * static_cast<double>(encoders_.period_ns()) * 1e-9;
    const auto w = static_cast<std::size_t>(window);
    left = static_cast<double>(left_ticks_[0] - left_ticks_[w]) * tick_m / span_s;
    right = static_cast<double>(right_ticks_[0] - right_ticks_[w]) * tick_m / span_s;
  }
  const double vehicle = measured(SensorChannel::kSpeed, 0.5 * (left + right), 0.0);
  const SensorFault& f = faults_[index(SensorChannel::kSpeed)];
  encoders_.set(left_, left);
  encoders_.set(right_, right);
  encoders_.set(vehicle_, vehicle);
  encoders_.set(encoder_state_, f.invalid ? 2.0 : 1.0);  // 1 valid, 2 invalid
  if (f.silent) {
    encoders_.skip_if_due(now_ns);
  } else {
    encoders_.send_if_due(*transports_.wheel_encoders, now_ns);
  }
}

void CanSensorNodes::tick(std::int64_t now_ns, const TractorTrailerPlant& plant, const CanActuatorNodes& actuators) noexcept {
  drain(transports_.hitch_sensor);
  drain(transports_.wheel_encoders);
  const auto& st = plant.state();
  send_steering(0, now_ns, st.delta_t_rad, st.delta_t_rate_rad_per_s, actuators.state(ActuatorNode::kTractorSteer));
  send_steering(1, now_ns, st.delta_i_rad, st.delta_i_rate_rad_per_s, actuators.state(ActuatorNode::kTrailerSteer));
  if (hitch_.due(now_ns)) {
    const SensorFault& f = faults_[index(SensorChannel::kHitchAngle)];
    hitch_.set(hitch_angle_, measured(SensorChannel::kHitchAngle, st.beta_rad, config_.angle_resolution_rad));
    hitch_.set(hitch_state_, f.invalid ? 2.0 : 1.0);
    if (f.silent) {
      hitch_.skip_if_due(now_ns);
    } else {
      hitch_.send_if_due(*transports_.hitch_sensor, now_ns);
    }
  }
  send_encoders(now_ns, plant);
  const bool hitch_invalid = faults_[index(SensorChannel::kHitchAngle)].invalid;
  const bool speed_invalid = faults_[index(SensorChannel::kSpeed)].invalid;
  hitch_heartbeat_.set(hitch_node_state_, hitch_invalid ? 2.0 : 1.0);
  encoder_heartbeat_.set(encoder_node_state_, speed_invalid ? 2.0 : 1.0);
  hitch_heartbeat_.send_if_due(*transports_.hitch_sensor, now_ns);
  encoder_heartbeat_.send_if_due(*transports_.wheel_encoders, now_ns);
}

std::uint64_t CanSensorNodes::frames_sent() const noexcept {
  return steering_[0].counts().sent + steering_[1].counts().sent + hitch_.counts().sent + encoders_.counts().sent +
         hitch_heartbeat_.counts().sent + encoder_heartbeat_.counts().sent;
}

}  // namespace hitch::hil::pxi
