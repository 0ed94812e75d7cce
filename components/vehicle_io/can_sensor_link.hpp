#pragma once
// The vehicle's CAN sensor inputs as the controller sees them: every frame from the transport
// (SocketCAN on the vehicle; the userspace or in-process bus against the HIL) is checked by a
// CanReceiverSet (DLC, CRC, alive counter, range, age against the DBC's HitchTimeoutMs), and
// the four measured signals of the paper come out with their validity, age and fault count:
// delta_t (TractorSteerFb), delta_i (TrailerSteerFb), beta (HitchAngle), v (WheelEncoders).
// Bus errors, error-passive and bus-off are tracked from the error frames, the link's own
// state (down, refused sends, receive-queue drops) from the transport. A frame is aged from
// its receive stamp when the transport stamps on CLOCK_MONOTONIC (SocketCAN), so time spent
// in the kernel's queue counts; otherwise from the poll's now. No allocation after configure().
#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "components/can_bus/can_receiver.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::vehicle_io {

enum class MeasuredSignal : std::uint8_t { kTractorSteering = 0, kTrailerSteering, kHitchAngle, kSpeed };
inline constexpr std::size_t kMeasuredSignalCount = 4;
const char* to_string(MeasuredSignal signal) noexcept;

struct CanMeasurement {
  double value = std::numeric_limits<double>::quiet_NaN();  // latest accepted value (rad, m/s)
  bool valid = false;          // accepted before, not stale, and its node reports it healthy
  bool stale = true;           // older than the message's timeout (or never received)
  bool node_reports_fault = false;  // ActuatorState 0/4, SensorState/EncoderState not 1
  double age_s = std::numeric_limits<double>::infinity();
  std::uint64_t faults = 0;    // the message's counted faults (CRC, counter, DLC, range, timeouts)
  std::uint64_t accepted = 0;
};

struct CanLinkCounts {
  std::uint64_t frames = 0;
  std::uint64_t rejected_frames = 0;  // failed a check (also counted per message)
  std::uint64_t bus_errors = 0;       // error frames received
  std::uint64_t bus_off_events = 0;
  std::uint64_t error_passive_events = 0;  // error frames that put the controller in passive
  std::uint64_t rx_overflows = 0;          // rx-overflow reports (frames lost before hitch)
  std::uint64_t link_down_polls = 0;       // polls that found the interface down or gone
  std::uint64_t receive_failures = 0; // closed or I/O error
  std::uint64_t poll_budget_hits = 0; // a poll stopped at max_frames_per_poll
};

class CanSensorLink {
 public:
  // database must outlive the link. Empty on success, else why (a message or signal missing).
  std::string configure(const can_bus::CanDatabase& database, can::CanTransport& transport,
                        std::size_t max_frames_per_poll = 256);

  // Receives every pending frame, then ages the messages at now_ns.
  void poll(std::int64_t now_ns) noexcept;

  CanMeasurement measurement(MeasuredSignal signal, std::int64_t now_ns) const noexcept;
  can::CanBusState bus_state() const noexcept { return transport_->bus_state(); }
  can::CanLinkStatus link_status() const noexcept { return transport_->link_status(); }
  const CanLinkCounts& counts() const noexcept { return counts_; }
  const can_bus::CanReceiverSet& receivers() const noexcept { return receivers_; }

 private:
  struct Source {
    std::uint32_t id = 0;
    int value_signal = -1;
    int state_signal = -1;
    bool actuator_state = false;  // ActuatorState (1..3 healthy) rather than a sensor state (1)
  };

  can::CanTransport* transport_ = nullptr;
  can_bus::CanReceiverSet receivers_;
  std::array<Source, kMeasuredSignalCount> sources_{};
  std::size_t max_frames_per_poll_ = 256;
  CanLinkCounts counts_{};
};

}  // namespace hitch::vehicle_io
