#pragma once
// The HIL's sensor side of the CAN bus, sent at the DBC's rates with alive
// counters and CRCs: TractorSteerFb and TrailerSteerFb (the potentiometer and the inductive
// sensor: actual angle plus noise, 1-degree resolution; the cylinder's rate; the actuator node's
// state), HitchAngle (beta at RJ1, 1-degree potentiometer), WheelEncoders (each rear wheel's
// speed from its encoder ticks over a window of frames; VehicleSpeed their mean), and the
// heartbeats of HITCH_SENSOR and WHEEL_ENC. Fault hooks per measured signal: stuck value,
// extra noise, invalid (the node flags its state invalid), silent (the message stops).
// Seeded noise: same seed, same frames. No allocation per tick.
#include <array>
#include <cstdint>
#include <string>

#include "hil/pxi/node_frame_sender.hpp"
#include "hil/plant/normal_sampler.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "hil/pxi/can_actuator_nodes.hpp"

namespace hitch::hil::pxi {

enum class SensorChannel : std::uint8_t { kTractorSteering = 0, kTrailerSteering, kHitchAngle, kSpeed };

struct SensorFault {
  bool stuck = false;          // keeps sending the value it had when the fault began
  double extra_sigma = 0.0;    // added Gaussian noise (rad or m/s)
  bool invalid = false;        // state field says invalid / fault
  bool silent = false;         // the message is not sent
};

struct SensorNodeTransports {
  can::CanTransport* tractor_steer = nullptr;  // shared with CanActuatorNodes: one ECU per axis
  can::CanTransport* trailer_steer = nullptr;
  can::CanTransport* hitch_sensor = nullptr;
  can::CanTransport* wheel_encoders = nullptr;
};

struct SensorNodesConfig {
  double angle_resolution_rad = 1.0 * kDegToRad;
  double angle_noise_sigma_rad = 0.005;
  int encoder_window_frames = 5;  // speed from the ticks over the last 5 frames (100 ms)
  std::uint64_t seed = 1;
};

class CanSensorNodes {
 public:
  static constexpr int kMaxEncoderWindow = 16;

  std::string configure(const can_bus::CanDatabase& database, const SensorNodeTransports& transports,
                        const SensorNodesConfig& config);

  // Sends what is due at now_ns from the plant's state; discards what the HITCH_SENSOR and
  // WHEEL_ENC endpoints received (they listen to nothing).
  void tick(std::int64_t now_ns, const TractorTrailerPlant& plant, const CanActuatorNodes& actuators) noexcept;

  void set_fault(SensorChannel channel, const SensorFault& fault) noexcept;
  const SensorFault& fault(SensorChannel channel) const noexcept { return faults_[index(channel)]; }
  // The value a stuck channel keeps sending (the last reading before the fault); NaN when the
  // channel is not stuck.
  double stuck_reading(SensorChannel channel) const noexcept;

  std::uint64_t frames_sent() const noexcept;

 private:
  static std::size_t index(SensorChannel c) noexcept { return static_cast<std::size_t>(c); }
  double measured(SensorChannel channel, double truth, double resolution) noexcept;
  void send_steering(std::size_t axis, std::int64_t now_ns, double angle, double rate, ActuatorState state) noexcept;
  void send_encoders(std::int64_t now_ns, const TractorTrailerPlant& plant) noexcept;

  SensorNodesConfig config_;
  SensorNodeTransports transports_;
  NormalSampler noise_{1};
  std::array<SensorFault, 4> faults_{};
  std::array<double, 4> last_sent_{};  // per channel, for the stuck fault
  std::array<NodeFrameSender, 2> steering_;  // tractor, trailer
  NodeFrameSender hitch_, encoders_, hitch_heartbeat_, encoder_heartbeat_;
  std::array<int, 2> steer_angle_{}, steer_rate_{}, steer_state_{};
  int hitch_angle_ = -1, hitch_state_ = -1;
  int left_ = -1, right_ = -1, vehicle_ = -1, encoder_state_ = -1;
  int hitch_node_state_ = -1, encoder_node_state_ = -1;
  std::array<std::int64_t, kMaxEncoderWindow + 1> left_ticks_{}, right_ticks_{};
  int encoder_samples_ = 0;
};

}  // namespace hitch::hil::pxi
