#include "hil/scenario/fault_spec.hpp"

#include <array>
#include <cstdio>

namespace hitch::hil {
namespace {

template <typename Enum, std::size_t N>
struct NameTable {
  std::array<std::pair<Enum, const char*>, N> entries;

  const char* name(Enum value) const noexcept {
    for (const auto& [v, n] : entries) {
      if (v == value) return n;
    }
    return "unknown";
  }
  std::optional<Enum> parse(std::string_view text) const noexcept {
    for (const auto& [v, n] : entries) {
      if (text == n) return v;
    }
    return std::nullopt;
  }
};

constexpr NameTable<FaultKind, kFaultKindCount> kKinds{{{
    {FaultKind::kGpsDropout, "gps_dropout"},
    {FaultKind::kGpsDegraded, "gps_degraded"},
    {FaultKind::kGpsJump, "gps_jump"},
    {FaultKind::kSolverOverrun, "solver_overrun"},
    {FaultKind::kCanLoss, "can_loss"},
    {FaultKind::kCanCorrupt, "can_corrupt"},
    {FaultKind::kCanBusOff, "can_bus_off"},
    {FaultKind::kSensorStuck, "sensor_stuck"},
    {FaultKind::kSensorNoise, "sensor_noise"},
    {FaultKind::kNan, "nan"},
    {FaultKind::kActuatorStuck, "actuator_stuck"},
    {FaultKind::kComponentCrash, "component_crash"},
}}};

constexpr NameTable<Antenna, 3> kAntennas{{{
    {Antenna::kTractor, "tractor"}, {Antenna::kTrailer, "trailer"}, {Antenna::kBoth, "both"}}}};

constexpr NameTable<contracts::FixRank, 3> kFixes{{{
    {contracts::FixRank::kRtkFloat, "rtk_float"}, {contracts::FixRank::kDgps, "dgps"}, {contracts::FixRank::kSingle, "single"}}}};

constexpr NameTable<SensorSignal, 4> kSensors{{{
    {SensorSignal::kHitchAngle, "hitch_angle"},
    {SensorSignal::kTractorSteering, "tractor_steering"},
    {SensorSignal::kTrailerSteering, "trailer_steering"},
    {SensorSignal::kSpeed, "speed"},
}}};

constexpr NameTable<MeasuredSignal, 6> kSignals{{{
    {MeasuredSignal::kHitchAngle, "hitch_angle"},
    {MeasuredSignal::kTractorSteering, "tractor_steering"},
    {MeasuredSignal::kTrailerSteering, "trailer_steering"},
    {MeasuredSignal::kSpeed, "speed"},
    {MeasuredSignal::kGpsTractor, "gps_tractor"},
    {MeasuredSignal::kGpsTrailer, "gps_trailer"},
}}};

constexpr NameTable<ActuatorName, 2> kActuators{{{
    {ActuatorName::kTractorSteering, "tractor_steering"}, {ActuatorName::kTrailerSteering, "trailer_steering"}}}};

constexpr NameTable<GraphComponent, 6> kComponents{{{
    {GraphComponent::kEstimator, "estimator"},
    {GraphComponent::kReference, "reference"},
    {GraphComponent::kTractor, "tractor"},
    {GraphComponent::kTrailer, "trailer"},
    {GraphComponent::kCentralized, "centralized"},
    {GraphComponent::kLowlevel, "lowlevel"},
}}};

struct KindFields {
  std::array<const char*, 3> allowed;
  std::array<const char*, 2> required;
};

// Indexed by FaultKind; empty slots are null.
constexpr std::array<KindFields, kFaultKindCount> kFields{{
    {{"antenna", nullptr, nullptr}, {nullptr, nullptr}},              // gps_dropout
    {{"antenna", "fix", "sigma_m"}, {nullptr, nullptr}},             // gps_degraded
    {{"antenna", "offset_m", nullptr}, {"offset_m", nullptr}},       // gps_jump
    {{"component", "extra_ms", nullptr}, {"component", "extra_ms"}},  // solver_overrun
    {{"message", "rate", nullptr}, {nullptr, nullptr}},              // can_loss
    {{"message", "rate", nullptr}, {nullptr, nullptr}},              // can_corrupt
    {{nullptr, nullptr, nullptr}, {nullptr, nullptr}},               // can_bus_off
    {{"sensor", nullptr, nullptr}, {"sensor", nullptr}},             // sensor_stuck
    {{"sensor", "sigma", nullptr}, {"sensor", "sigma"}},             // sensor_noise
    {{"signal", nullptr, nullptr}, {"signal", nullptr}},             // nan
    {{"actuator", nullptr, nullptr}, {"actuator", nullptr}},         // actuator_stuck
    {{"component", nullptr, nullptr}, {"component", nullptr}},       // component_crash
}};

template <std::size_t N>
bool contains(const std::array<const char*, N>& names, std::string_view field) noexcept {
  for (const char* n : names) {
    if (n && field == n) return true;
  }
  return false;
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace

double typical_sigma_m(contracts::FixRank fix) noexcept {
  switch (fix) {
    case contracts::FixRank::kRtkFloat: return 0.3;
    case contracts::FixRank::kDgps: return 0.7;
    case contracts::FixRank::kSingle:
    case contracts::FixRank::kNone:
    case contracts::FixRank::kRtkFixed: break;
  }
  return 2.0;
}

const char* to_string(FaultKind kind) noexcept { return kKinds.name(kind); }
const char* to_string(Antenna antenna) noexcept { return kAntennas.name(antenna); }
const char* to_string(SensorSignal sensor) noexcept { return kSensors.name(sensor); }
const char* to_string(MeasuredSignal signal) noexcept { return kSignals.name(signal); }
const char* to_string(ActuatorName actuator) noexcept { return kActuators.name(actuator); }
const char* to_string(GraphComponent component) noexcept { return kComponents.name(component); }

std::optional<FaultKind> fault_kind_from_string(std::string_view name) noexcept { return kKinds.parse(name); }
std::optional<Antenna> antenna_from_string(std::string_view name) noexcept { return kAntennas.parse(name); }
std::optional<contracts::FixRank> fix_quality_from_string(std::string_view name) noexcept { return kFixes.parse(name); }
std::optional<SensorSignal> sensor_from_string(std::string_view name) noexcept { return kSensors.parse(name); }
std::optional<MeasuredSignal> measured_signal_from_string(std::string_view name) noexcept {
  return kSignals.parse(name);
}
std::optional<ActuatorName> actuator_from_string(std::string_view name) noexcept { return kActuators.parse(name); }
std::optional<GraphComponent> component_from_string(std::string_view name) noexcept {
  return kComponents.parse(name);
}

bool fault_field_allowed(FaultKind kind, std::string_view field) noexcept {
  return contains(kFields[static_cast<std::size_t>(kind)].allowed, field);
}

bool fault_field_required(FaultKind kind, std::string_view field) noexcept {
  return contains(kFields[static_cast<std::size_t>(kind)].required, field);
}

std::string to_yaml_flow(const FaultSpec& f) {
  std::string out = std::string("{kind: ") + to_string(f.kind) + ", at_s: " + number(f.at_s);
  if (f.duration_s) out += ", duration_s: " + number(*f.duration_s);
  auto add = [&](const char* field, const std::string& value) {
    if (fault_field_allowed(f.kind, field)) out += std::string(", ") + field + ": " + value;
  };
  add("antenna", to_string(f.antenna));
  add("fix", to_string(f.fix));
  if (f.sigma_m > 0.0) add("sigma_m", number(f.sigma_m));
  add("offset_m", number(f.offset_m));
  add("component", to_string(f.component));
  add("extra_ms", number(f.extra_ms));
  add("message", f.message);
  add("rate", number(f.rate));
  add("sensor", to_string(f.sensor));
  add("sigma", number(f.sigma));
  add("signal", to_string(f.signal));
  add("actuator", to_string(f.actuator));
  return out + "}";
}

}  // namespace hitch::hil
