#include "components/vehicle_io/can_sensor_link.hpp"

#include <cmath>

namespace hitch::vehicle_io {
namespace {

struct SourceName {
  const char* message;
  const char* value;
  const char* state;
  bool actuator_state;
};

constexpr std::array<SourceName, kMeasuredSignalCount> kSources{{
    {"TractorSteerFb", "SteerAngle", "ActuatorState", true},
    {"TrailerSteerFb", "SteerAngle", "ActuatorState", true},
    {"HitchAngle", "HitchAngle", "SensorState", false},
    {"WheelEncoders", "VehicleSpeed", "EncoderState", false},
}};

}  // namespace

const char* to_string(MeasuredSignal signal) noexcept {
  switch (signal) {
    case MeasuredSignal::kTractorSteering: return "tractor_steering";
    case MeasuredSignal::kTrailerSteering: return "trailer_steering";
    case MeasuredSignal::kHitchAngle: return "hitch_angle";
    case MeasuredSignal::kSpeed: return "speed";
  }
  return "unknown";
}

std::string CanSensorLink::configure(const can_bus::CanDatabase& database, can::CanTransport& transport,
                                     std::size_t max_frames_per_poll) {
  for (std::size_t i = 0; i < kSources.size(); ++i) {
    const auto* message = database.find(kSources[i].message);
    if (message == nullptr) return std::string("the DBC has no message ") + kSources[i].message;
    const int value = message->signal_index(kSources[i].value);
    const int state = message->signal_index(kSources[i].state);
    if (value < 0 || state < 0) {
      return std::string(kSources[i].message) + " lacks " + kSources[i].value + " or " + kSources[i].state;
    }
    sources_[i] = Source{message->id, value, state, kSources[i].actuator_state};
  }
  if (max_frames_per_poll == 0) return "max_frames_per_poll must be positive";
  transport_ = &transport;
  receivers_.configure(database, 100'000'000);
  max_frames_per_poll_ = max_frames_per_poll;
  counts_ = CanLinkCounts{};
  return {};
}

void CanSensorLink::poll(std::int64_t now_ns) noexcept {
  if (transport_ == nullptr) return;
  transport_->on_tick(now_ns);
  can::CanReceived received;
  const bool stamps_monotonic = transport_->timestamps_are_monotonic();
  std::size_t n = 0;
  for (; n < max_frames_per_poll_; ++n) {
    const can::CanIoStatus status = transport_->receive(received);
    if (status == can::CanIoStatus::kWouldBlock) break;
    if (status == can::CanIoStatus::kOk) {
      ++counts_.frames;
      // A stamp after now is a frame that arrived during this poll: it is now's.
      const bool stamped = stamps_monotonic && received.timestamp_ns > 0 && received.timestamp_ns <= now_ns;
      if (!receivers_.on_frame(received.frame, stamped ? received.timestamp_ns : now_ns).accepted()) {
        ++counts_.rejected_frames;
      }
    } else if (status == can::CanIoStatus::kBusError) {
      ++counts_.bus_errors;
      if (received.error.bus_off) ++counts_.bus_off_events;
      if (received.error.error_passive) ++counts_.error_passive_events;
      if (received.error.rx_overflow) ++counts_.rx_overflows;
    } else if (status == can::CanIoStatus::kLinkDown) {
      ++counts_.link_down_polls;
      break;
    } else {
      ++counts_.receive_failures;
      break;
    }
  }
  if (n == max_frames_per_poll_) ++counts_.poll_budget_hits;
  receivers_.check_timeouts(now_ns);
}

CanMeasurement CanSensorLink::measurement(MeasuredSignal signal, std::int64_t now_ns) const noexcept {
  CanMeasurement m;
  if (transport_ == nullptr) return m;
  const Source& source = sources_[static_cast<std::size_t>(signal)];
  const can_bus::MessageReceiver* receiver = receivers_.find(source.id);
  if (receiver == nullptr) return m;
  m.faults = receiver->faults().faults();
  m.accepted = receiver->faults().accepted;
  if (!receiver->has_value()) return m;
  const auto values = receiver->values();
  m.value = values[static_cast<std::size_t>(source.value_signal)];
  const double state = values[static_cast<std::size_t>(source.state_signal)];
  // ActuatorState: 0 off, 1 ready, 2 active, 3 holding, 4 fault; sensor states: 1 valid.
  m.node_reports_fault = source.actuator_state ? (state < 0.5 || state > 3.5) : std::abs(state - 1.0) > 0.5;
  m.age_s = static_cast<double>(receiver->age_ns(now_ns)) * 1e-9;
  m.stale = receiver->is_stale(now_ns);
  m.valid = !m.stale && !m.node_reports_fault && std::isfinite(m.value);
  return m;
}

}  // namespace hitch::vehicle_io
