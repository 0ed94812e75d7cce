#include "hil/pxi/pxi_faults.hpp"

#include <cmath>
#include <limits>

namespace hitch::hil::pxi {
namespace {

bool names(Antenna a, GpsAntenna which) noexcept {
  return a == Antenna::kBoth || (a == Antenna::kTractor) == (which == GpsAntenna::kTractor);
}

SensorChannel channel(SensorSignal s) noexcept {
  switch (s) {
    case SensorSignal::kHitchAngle: return SensorChannel::kHitchAngle;
    case SensorSignal::kTractorSteering: return SensorChannel::kTractorSteering;
    case SensorSignal::kTrailerSteering: return SensorChannel::kTrailerSteering;
    case SensorSignal::kSpeed: break;
  }
  return SensorChannel::kSpeed;
}

}  // namespace

double PxiFaults::stuck_reading(PxiHil& hil, SensorSignal signal) noexcept {
  return hil.sensor_nodes().stuck_reading(channel(signal));
}

namespace {

// The sensor a nan fault poisons; false for the GPS signals.
bool sensor_of(MeasuredSignal s, SensorChannel& out) noexcept {
  switch (s) {
    case MeasuredSignal::kHitchAngle: out = SensorChannel::kHitchAngle; return true;
    case MeasuredSignal::kTractorSteering: out = SensorChannel::kTractorSteering; return true;
    case MeasuredSignal::kTrailerSteering: out = SensorChannel::kTrailerSteering; return true;
    case MeasuredSignal::kSpeed: out = SensorChannel::kSpeed; return true;
    case MeasuredSignal::kGpsTractor:
    case MeasuredSignal::kGpsTrailer: break;
  }
  return false;
}

bool poisons_gps(const FaultSpec& f, GpsAntenna which) noexcept {
  if (f.kind != FaultKind::kNan) return false;
  return which == GpsAntenna::kTractor ? f.signal == MeasuredSignal::kGpsTractor : f.signal == MeasuredSignal::kGpsTrailer;
}

}  // namespace

bool PxiFaults::handles(FaultKind kind) noexcept {
  return kind != FaultKind::kSolverOverrun && kind != FaultKind::kComponentCrash;
}

std::string PxiFaults::configure(const std::vector<FaultSpec>& faults, const can_bus::CanDatabase& database) {
  entries_.clear();
  started_ = 0;
  for (const FaultSpec& f : faults) {
    if (std::string error = add(f, database); !error.empty()) return error;
  }
  return {};
}

std::string PxiFaults::add(const FaultSpec& f, const can_bus::CanDatabase& database) {
  if (!handles(f.kind)) return {};
  Entry e{f};
  if (f.kind == FaultKind::kCanLoss || f.kind == FaultKind::kCanCorrupt) {
    if (f.message == "all") {
      e.can_id = can::kEveryId;
    } else if (const auto* m = database.find(f.message)) {
      e.can_id = m->id;
    } else {
      return "fault at line " + std::to_string(f.line) + ": the DBC has no message " + f.message;
    }
    if (!(f.rate >= 0.0 && f.rate <= 1.0)) return "fault at line " + std::to_string(f.line) + ": rate outside [0, 1]";
  }
  entries_.push_back(e);
  return {};
}

void PxiFaults::apply(double t_s, std::int64_t now_ns, PxiHil& hil, const TractorTrailerPlant& plant) noexcept {
  bool can_rules_changed = false;
  for (Entry& e : entries_) {
    const bool active = e.spec.active_at(t_s);
    if (active == e.active) continue;
    e.active = active;
    if (e.spec.kind == FaultKind::kCanLoss || e.spec.kind == FaultKind::kCanCorrupt) can_rules_changed = true;
    if (!active) continue;
    ++started_;
    if (e.spec.kind == FaultKind::kGpsJump) {
      // "To the left of the body's heading", fixed at the jump's start.
      const double heading = e.spec.antenna == Antenna::kTrailer ? plant.trailer_heading_rad() : plant.state().theta_rad;
      e.offset_east_m = -std::sin(heading) * e.spec.offset_m;
      e.offset_north_m = std::cos(heading) * e.spec.offset_m;
    } else if (e.spec.kind == FaultKind::kCanBusOff) {
      const std::int64_t duration_ns = e.spec.duration_s ? std::llround(*e.spec.duration_s * 1e9)
                                                         : std::numeric_limits<std::int64_t>::max() / 4;
      if (hil.lockstep_bus() != nullptr) hil.lockstep_bus()->inject_bus_off(0, duration_ns);
      if (hil.broker() != nullptr) hil.broker()->inject_bus_off("HITCH_CTRL", now_ns, duration_ns);
    }
  }

  for (const GpsAntenna which : {GpsAntenna::kTractor, GpsAntenna::kTrailer}) {
    bool stopped = false;
    std::optional<GpsDegradation> degradation;
    double east = 0.0;
    double north = 0.0;
    for (const Entry& e : entries_) {
      if (!e.active) continue;
      const auto& f = e.spec;
      if (poisons_gps(f, which)) degradation = GpsDegradation{contracts::FixQuality::kInvalid, 0.0, 3, 99.0};
      if (f.kind == FaultKind::kNan || !names(f.antenna, which)) continue;
      if (f.kind == FaultKind::kGpsDropout) stopped = true;
      if (f.kind == FaultKind::kGpsDegraded && !degradation) {
        GpsDegradation d;
        d.quality = contracts::gga_quality_of(f.fix);
        d.sigma_m = f.sigma_m > 0.0 ? f.sigma_m : typical_sigma_m(f.fix);
        degradation = d;
      }
      if (f.kind == FaultKind::kGpsJump) {
        east += e.offset_east_m;
        north += e.offset_north_m;
      }
    }
    GpsReceiverEmulator& receiver = hil.gps(which);
    receiver.set_stopped(stopped);
    receiver.set_degradation(degradation);
    receiver.set_offset(east, north);
  }

  for (const SensorChannel c : {SensorChannel::kTractorSteering, SensorChannel::kTrailerSteering,
                                SensorChannel::kHitchAngle, SensorChannel::kSpeed}) {
    SensorFault fault;
    for (const Entry& e : entries_) {
      if (!e.active) continue;
      const auto& f = e.spec;
      if (f.kind == FaultKind::kSensorStuck && channel(f.sensor) == c) fault.stuck = true;
      if (f.kind == FaultKind::kSensorNoise && channel(f.sensor) == c) fault.extra_sigma += f.sigma;
      SensorChannel poisoned{};
      if (f.kind == FaultKind::kNan && sensor_of(f.signal, poisoned) && poisoned == c) fault.invalid = true;
    }
    const SensorFault& current = hil.sensor_nodes().fault(c);
    if (current.stuck != fault.stuck || current.extra_sigma != fault.extra_sigma || current.invalid != fault.invalid) {
      hil.sensor_nodes().set_fault(c, fault);
    }
  }

  bool tractor_stuck = false;
  bool trailer_stuck = false;
  for (const Entry& e : entries_) {
    if (!e.active || e.spec.kind != FaultKind::kActuatorStuck) continue;
    (e.spec.actuator == ActuatorName::kTractorSteering ? tractor_stuck : trailer_stuck) = true;
  }
  hil.actuator_nodes().set_stuck(ActuatorNode::kTractorSteer, tractor_stuck);
  hil.actuator_nodes().set_stuck(ActuatorNode::kTrailerSteer, trailer_stuck);

  if (can_rules_changed) {
    can::CanFaultInjector& injector = hil.lockstep_bus() != nullptr ? hil.lockstep_bus()->faults() : hil.broker()->faults();
    injector.clear_rules();
    for (const Entry& e : entries_) {
      if (!e.active) continue;
      can::CanFaultRule rule;
      rule.id = e.can_id;
      if (e.spec.kind == FaultKind::kCanLoss) rule.drop_probability = e.spec.rate;
      else if (e.spec.kind == FaultKind::kCanCorrupt) rule.corrupt_probability = e.spec.rate;
      else continue;
      injector.add_rule(rule);
    }
  }
}

}  // namespace hitch::hil::pxi
