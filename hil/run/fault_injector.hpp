#pragma once
// The scenario's faults applied to what the vehicle side receives and to what the plant does
// (specs/hil-interface.md). The HIL side of the lockstep calls it every 10 ms tick:
//   begin_tick    which faults are active now (start and end become events);
//   gps           gps_dropout, gps_degraded, gps_jump, nan on gps_*: the fixes the stack gets;
//   sensors       sensor_stuck, sensor_noise, nan, and the CAN faults on the four feedback
//                 messages: the channels the stack gets, and the CAN driver's counters;
//   actuators     actuator_stuck (the plant's actuator holds its position), and the command
//                 messages the CAN faults drop (an actuator node keeps its last command);
//   solve_extra_ms, crashed   solver_overrun and component_crash for the loop to apply.
//
// Until the PXI CAN path is wired in, each 100 Hz sensor sample stands for one frame of its
// feedback message and each actuator command for one frame of its command message: a lost
// frame is a missing channel, a corrupt one a missing channel and a checksum failure.
// Heartbeat messages are not emulated; naming one in can_loss or can_corrupt changes nothing.
//
// Deterministic: every random draw (noise, loss and corruption at `rate`) comes from one
// sampler seeded from the run's seed, in tick order; nothing reads a clock.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "components/gps/nmea_types.hpp"
#include "hil/plant/normal_sampler.hpp"
#include "hil/plant/paper_plant.hpp"
#include "hil/plant/sensors.hpp"
#include "hil/scenario/fault_spec.hpp"

namespace hitch::hil {

// The CAN messages the emulation carries, in schemas/hitch.dbc's names.
enum class CanMessage : std::uint8_t {
  kTractorSteerFb = 0,  // received by hitch
  kTrailerSteerFb,
  kHitchAngle,
  kWheelEncoders,
  kTractorSteerCmd,     // sent by hitch
  kTrailerSteerCmd,
  kSpeedValveCmd,
};
inline constexpr int kCanMessages = 7;
inline constexpr int kReceivedCanMessages = 4;  // the first four: what the supervisor watches
const char* to_string(CanMessage message) noexcept;

struct CanMessageCounters {
  double last_valid_s = 0.0;  // simulated time of the newest valid frame
  bool received_once = false;
  std::uint64_t frames = 0;
  std::uint64_t lost = 0;
  std::uint64_t checksum_failures = 0;
};

struct CanCounters {
  bool bus_off = false;
  std::array<CanMessageCounters, kCanMessages> messages{};
};

// One antenna's delivery this GPS period: absent on a dropout.
struct AntennaDelivery {
  std::optional<double> x_m;
  std::optional<double> y_m;
  ::hitch::gps::FixQuality quality = ::hitch::gps::FixQuality::kRtkFixed;
};

struct GpsDelivery {
  AntennaDelivery tractor;
  AntennaDelivery trailer;
};

struct SensorDelivery {
  std::optional<double> delta_t_rad;
  std::optional<double> delta_i_rad;
  std::optional<double> hitch_angle_rad;
  std::optional<double> speed_mps;
};

enum class InjectionEdge : std::uint8_t { kStart, kEnd };

struct InjectionEvent {
  double t_s = 0.0;
  std::size_t fault_index = 0;  // into the scenario's faults
  InjectionEdge edge = InjectionEdge::kStart;
};

class FaultInjector {
 public:
  FaultInjector(const std::vector<FaultSpec>& faults, std::uint64_t seed);

  void begin_tick(double t_s);

  GpsDelivery gps(const GpsFix& measured, const PlantState& truth);
  SensorDelivery sensors(const AngleAndSpeedReading& measured);
  // The command each actuator acts on this tick, given what hitch sent.
  ActuatorCommand actuators(const ActuatorCommand& sent, const PlantState& truth);

  // Simulated execution time added to this component's solve (the largest active overrun).
  double solve_extra_ms(GraphComponent component) const noexcept;
  bool crashed(GraphComponent component) const noexcept;

  const CanCounters& can() const noexcept { return can_; }
  bool active(std::size_t fault_index) const noexcept { return active_[fault_index] != 0; }
  // When each fault started (NaN while it has not); the run's summary judges detection from it.
  double started_at_s(std::size_t fault_index) const noexcept { return started_at_s_[fault_index]; }
  // sensor_stuck: the reading it froze at; actuator_stuck: the position it holds (NaN before).
  double held_value(std::size_t fault_index) const noexcept { return held_value_[fault_index]; }
  const std::vector<InjectionEvent>& events() const noexcept { return events_; }
  const std::vector<FaultSpec>& faults() const noexcept { return faults_; }

 private:
  bool frame_arrives(CanMessage message);
  void apply_antenna(AntennaDelivery& antenna, Antenna which, double heading_rad);
  double sensor_value(SensorSignal sensor, double measured);

  std::vector<FaultSpec> faults_;
  std::vector<char> active_;
  std::vector<double> started_at_s_;
  std::vector<double> held_value_;  // sensor_stuck: the reading at onset; actuator_stuck: the position
  std::vector<InjectionEvent> events_;
  NormalSampler random_;
  CanCounters can_;
  double t_s_ = 0.0;
  ActuatorCommand last_received_{};
  bool any_command_received_ = false;
};

}  // namespace hitch::hil
