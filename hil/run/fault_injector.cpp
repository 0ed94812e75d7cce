#include "hil/run/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hil/run/true_signal.hpp"

namespace hitch::hil {
namespace {

constexpr double kNotYet = std::numeric_limits<double>::quiet_NaN();

constexpr std::array<const char*, kCanMessages> kCanNames{
    "TractorSteerFb", "TrailerSteerFb", "HitchAngle", "WheelEncoders", "TractorSteerCmd", "TrailerSteerCmd",
    "SpeedValveCmd"};

}  // namespace

const char* to_string(CanMessage message) noexcept { return kCanNames[static_cast<std::size_t>(message)]; }

FaultInjector::FaultInjector(const std::vector<FaultSpec>& faults)
    : faults_(faults), active_(faults.size(), 0), started_at_s_(faults.size(), kNotYet), held_value_(faults.size(), kNotYet) {
  events_.reserve(2 * faults.size());
}

void FaultInjector::add(const FaultSpec& fault) {
  faults_.push_back(fault);
  active_.push_back(0);
  started_at_s_.push_back(kNotYet);
  held_value_.push_back(kNotYet);
}

void FaultInjector::begin_tick(double t_s) {
  now_s_ = t_s;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const bool now = faults_[i].active_at(t_s);
    if (now && !active_[i]) {
      started_at_s_[i] = t_s;
      held_value_[i] = kNotYet;
      events_.push_back({t_s, i, InjectionEdge::kStart});
    } else if (!now && active_[i]) {
      events_.push_back({t_s, i, InjectionEdge::kEnd});
    }
    active_[i] = now ? 1 : 0;
  }
}

void FaultInjector::hold_at_onset(const PlantState& truth) noexcept {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!active_[i] || !std::isnan(held_value_[i])) continue;
    if (f.kind == FaultKind::kSensorStuck) held_value_[i] = true_sensor_value(f.sensor, truth);
    if (f.kind == FaultKind::kActuatorStuck) {
      held_value_[i] = f.actuator == ActuatorName::kTractorSteering ? truth.delta_t_rad : truth.delta_i_rad;
    }
  }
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
  bool earlier = false;
  bool starting = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (!active_[i] || faults_[i].kind != FaultKind::kComponentCrash || faults_[i].component != component) continue;
    (started_at_s_[i] == now_s_ ? starting : earlier) = true;
  }
  // A crash that begins while an earlier one of the same component lasts (the vehicle may have
  // restarted the component meanwhile) is one tick up first, so that it is a crash of its own.
  if (earlier && starting) return false;
  return earlier || starting;
}

}  // namespace hitch::hil
