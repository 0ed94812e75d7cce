#include "hil/run/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

namespace hitch::hil {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Keeps the fault stream apart from the sensors' noise stream of the same seed.
constexpr std::uint64_t kFaultStreamSalt = 0x9e3779b97f4a7c15ULL;

constexpr std::array<const char*, kCanMessages> kCanNames{
    "TractorSteerFb", "TrailerSteerFb", "HitchAngle", "WheelEncoders", "TractorSteerCmd", "TrailerSteerCmd",
    "SpeedValveCmd"};

bool covers(Antenna fault, Antenna antenna) { return fault == Antenna::kBoth || fault == antenna; }

bool names(const FaultSpec& f, CanMessage message) {
  return f.message == "all" || std::string_view(f.message) == kCanNames[static_cast<std::size_t>(message)];
}

gps::FixQuality reported_quality(FixQuality fix) {
  switch (fix) {
    case FixQuality::kRtkFloat: return gps::FixQuality::kRtkFloat;
    case FixQuality::kDgps: return gps::FixQuality::kDgps;
    case FixQuality::kSingle: return gps::FixQuality::kGps;
  }
  return gps::FixQuality::kGps;
}

MeasuredSignal as_measured(SensorSignal sensor) {
  switch (sensor) {
    case SensorSignal::kHitchAngle: return MeasuredSignal::kHitchAngle;
    case SensorSignal::kTractorSteering: return MeasuredSignal::kTractorSteering;
    case SensorSignal::kTrailerSteering: return MeasuredSignal::kTrailerSteering;
    case SensorSignal::kSpeed: return MeasuredSignal::kSpeed;
  }
  return MeasuredSignal::kSpeed;
}

}  // namespace

const char* to_string(CanMessage message) noexcept { return kCanNames[static_cast<std::size_t>(message)]; }

FaultInjector::FaultInjector(const std::vector<FaultSpec>& faults, std::uint64_t seed)
    : faults_(faults),
      active_(faults.size(), 0),
      started_at_s_(faults.size(), kNaN),
      held_value_(faults.size(), kNaN),
      random_(seed ^ kFaultStreamSalt) {
  events_.reserve(2 * faults.size());
}

void FaultInjector::begin_tick(double t_s) {
  t_s_ = t_s;
  can_.bus_off = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const bool now = faults_[i].active_at(t_s);
    if (now && !active_[i]) {
      started_at_s_[i] = t_s;
      held_value_[i] = kNaN;
      events_.push_back({t_s, i, InjectionEdge::kStart});
    } else if (!now && active_[i]) {
      events_.push_back({t_s, i, InjectionEdge::kEnd});
    }
    active_[i] = now ? 1 : 0;
    if (now && faults_[i].kind == FaultKind::kCanBusOff) can_.bus_off = true;
  }
}

bool FaultInjector::frame_arrives(CanMessage message) {
  auto& counters = can_.messages[static_cast<std::size_t>(message)];
  ++counters.frames;
  bool lost = can_.bus_off;
  bool corrupt = false;
  for (std::size_t i = 0; i < faults_.size() && !lost; ++i) {
    const FaultSpec& f = faults_[i];
    if (!active_[i] || !names(f, message)) continue;
    const bool hit = f.rate >= 1.0 || random_.uniform() < f.rate;
    if (f.kind == FaultKind::kCanLoss && hit) lost = true;
    if (f.kind == FaultKind::kCanCorrupt && hit) corrupt = true;
  }
  if (lost) {
    ++counters.lost;
    return false;
  }
  if (corrupt) {
    ++counters.checksum_failures;
    return false;
  }
  counters.last_valid_s = t_s_;
  counters.received_once = true;
  return true;
}

void FaultInjector::apply_antenna(AntennaDelivery& antenna, Antenna which, double heading_rad) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!active_[i]) continue;
    const bool here = covers(f.antenna, which);
    if (f.kind == FaultKind::kGpsDegraded && here) {
      antenna.x_m = *antenna.x_m + random_.normal(f.sigma_m);
      antenna.y_m = *antenna.y_m + random_.normal(f.sigma_m);
      antenna.quality = reported_quality(f.fix);
    } else if (f.kind == FaultKind::kGpsJump && here) {
      // To the left of the body's heading: a lateral jump, the one the controllers feel most.
      antenna.x_m = *antenna.x_m - std::sin(heading_rad) * f.offset_m;
      antenna.y_m = *antenna.y_m + std::cos(heading_rad) * f.offset_m;
    } else if (f.kind == FaultKind::kNan &&
               f.signal == (which == Antenna::kTractor ? MeasuredSignal::kGpsTractor : MeasuredSignal::kGpsTrailer)) {
      antenna.x_m = kNaN;
      antenna.y_m = kNaN;
    }
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (active_[i] && faults_[i].kind == FaultKind::kGpsDropout && covers(faults_[i].antenna, which)) {
      antenna.x_m.reset();
      antenna.y_m.reset();
      antenna.quality = ::hitch::gps::FixQuality::kInvalid;
    }
  }
}

GpsDelivery FaultInjector::gps(const GpsFix& measured, const PlantState& truth) {
  GpsDelivery out;
  out.tractor.x_m = measured.tractor_x_m;
  out.tractor.y_m = measured.tractor_y_m;
  out.trailer.x_m = measured.trailer_x_m;
  out.trailer.y_m = measured.trailer_y_m;
  apply_antenna(out.tractor, Antenna::kTractor, truth.pose(2));
  apply_antenna(out.trailer, Antenna::kTrailer, truth.pose(5));
  return out;
}

double FaultInjector::sensor_value(SensorSignal sensor, double measured) {
  double value = measured;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!active_[i]) continue;
    if (f.kind == FaultKind::kSensorStuck && f.sensor == sensor) {
      if (std::isnan(held_value_[i])) held_value_[i] = measured;  // frozen at the first reading
      value = held_value_[i];
    } else if (f.kind == FaultKind::kSensorNoise && f.sensor == sensor) {
      value += random_.normal(f.sigma);
    } else if (f.kind == FaultKind::kNan && f.signal == as_measured(sensor)) {
      value = kNaN;
    }
  }
  return value;
}

SensorDelivery FaultInjector::sensors(const AngleAndSpeedReading& measured) {
  SensorDelivery out;
  const double delta_t = sensor_value(SensorSignal::kTractorSteering, measured.delta_t_rad);
  const double delta_i = sensor_value(SensorSignal::kTrailerSteering, measured.delta_i_rad);
  const double beta = sensor_value(SensorSignal::kHitchAngle, measured.hitch_angle_rad);
  const double speed = sensor_value(SensorSignal::kSpeed, measured.speed_mps);
  if (frame_arrives(CanMessage::kTractorSteerFb)) out.delta_t_rad = delta_t;
  if (frame_arrives(CanMessage::kTrailerSteerFb)) out.delta_i_rad = delta_i;
  if (frame_arrives(CanMessage::kHitchAngle)) out.hitch_angle_rad = beta;
  if (frame_arrives(CanMessage::kWheelEncoders)) out.speed_mps = speed;
  return out;
}

ActuatorCommand FaultInjector::actuators(const ActuatorCommand& sent, const PlantState& truth) {
  if (frame_arrives(CanMessage::kTractorSteerCmd) || !any_command_received_) last_received_.delta_t_rad = sent.delta_t_rad;
  if (frame_arrives(CanMessage::kTrailerSteerCmd) || !any_command_received_) last_received_.delta_i_rad = sent.delta_i_rad;
  if (frame_arrives(CanMessage::kSpeedValveCmd) || !any_command_received_) last_received_.speed_mps = sent.speed_mps;
  any_command_received_ = true;
  ActuatorCommand acting = last_received_;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!active_[i] || f.kind != FaultKind::kActuatorStuck) continue;
    const bool tractor = f.actuator == ActuatorName::kTractorSteering;
    // The actuator holds the position it had at onset: commanding exactly that position makes
    // the plant's lag and rate limit leave it where it is.
    if (std::isnan(held_value_[i])) held_value_[i] = tractor ? truth.delta_t_rad : truth.delta_i_rad;
    (tractor ? acting.delta_t_rad : acting.delta_i_rad) = held_value_[i];
  }
  return acting;
}

double FaultInjector::solve_extra_ms(GraphComponent component) const noexcept {
  double extra_ms = 0.0;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (active_[i] && f.kind == FaultKind::kSolverOverrun && f.component == component) {
      extra_ms = std::max(extra_ms, f.extra_ms);
    }
  }
  return extra_ms;
}

bool FaultInjector::crashed(GraphComponent component) const noexcept {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (active_[i] && faults_[i].kind == FaultKind::kComponentCrash && faults_[i].component == component) return true;
  }
  return false;
}

}  // namespace hitch::hil
