#pragma once
// The scenario's fault timeline (docs/hil-interface.md) for the run loop, and the faults that
// are the runtime's rather than the I/O's. Every 10 ms tick:
//   begin_tick       which faults are active now (start and end become events.jsonl's lines);
//   hold_at_onset    the true value a sensor_stuck or actuator_stuck fault froze (the judge's
//                    reference for when the fault began to matter);
//   solve_extra_ms, crashed   solver_overrun and component_crash, which the vehicle loop's
//                    hooks apply (a lockstep HIL's simulated solve time and crashes).
// The I/O faults (gps_*, nan, can_*, sensor_*, actuator_stuck) act on the PXI devices through
// hil::pxi::PxiFaults, the one mapping of them; nothing here changes what the vehicle receives.
// Nothing here reads a clock or draws a random number.
#include <array>
#include <cstdint>
#include <vector>

#include "hil/plant/paper_plant.hpp"
#include "hil/scenario/fault_spec.hpp"

namespace hitch::hil {

// The CAN messages of schemas/hitch.dbc the faults name and the judge weighs.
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

enum class InjectionEdge : std::uint8_t { kStart, kEnd };

struct InjectionEvent {
  double t_s = 0.0;
  std::size_t fault_index = 0;  // into the scenario's faults
  InjectionEdge edge = InjectionEdge::kStart;
};

class FaultInjector {
 public:
  explicit FaultInjector(const std::vector<FaultSpec>& faults);

  // A fault injected while the run goes on (hitch hil inject); it takes the next index.
  void add(const FaultSpec& fault);

  void begin_tick(double t_s);
  void hold_at_onset(const PlantState& truth) noexcept;

  // Simulated execution time added to this component's step (the largest active overrun).
  double solve_extra_ms(GraphComponent component) const noexcept;
  bool crashed(GraphComponent component) const noexcept;

  bool active(std::size_t fault_index) const noexcept { return active_[fault_index] != 0; }
  // When each fault started (NaN while it has not); the run's summary judges detection from it.
  double started_at_s(std::size_t fault_index) const noexcept { return started_at_s_[fault_index]; }
  // sensor_stuck: the true signal when it froze; actuator_stuck: the position it holds (NaN before).
  double held_value(std::size_t fault_index) const noexcept { return held_value_[fault_index]; }
  const std::vector<InjectionEvent>& events() const noexcept { return events_; }
  const std::vector<FaultSpec>& faults() const noexcept { return faults_; }

 private:
  std::vector<FaultSpec> faults_;
  std::vector<char> active_;
  std::vector<double> started_at_s_;
  double now_s_ = 0.0;  // of the tick begun last
  std::vector<double> held_value_;
  std::vector<InjectionEvent> events_;
};

}  // namespace hitch::hil
